// The command line of every program: CLI11's parser under the project's exit-code contract.
// --help exits 0 with its text; every parser error is bad input: one line on stderr, exit 2.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>

namespace sage {

// The exit status of bad input, the same in every program.
inline constexpr int kExitBadInput = 2;

// Parses argv into `app`. Returns nullopt when the program should go on, else the status it
// exits with: 0 after --help (printed on stdout), kExitBadInput after an unknown option, a bad or
// missing value or a failed check, printed on stderr as "<program>: <what>" on one line.
std::optional<int> ParseCommandLine(CLI::App& app, int argc, const char* const* argv);

// A check for a finite number > 0 whose error reads "must be a positive number" (CLI11's own
// PositiveNumber also rejects 0 but prints the range up to the largest double, 309 digits).
CLI::Validator PositiveFinite();
// The same for a finite number >= 0 ("must be a non-negative number").
CLI::Validator NonNegativeFinite();

// The most CPU threads a program accepts: far above any machine it runs on, low enough that a
// typo cannot start thousands of threads.
inline constexpr int kMaxThreads = 256;

// A check for a thread count: an integer from 0 (all cores) to kMaxThreads.
CLI::Validator ThreadCount();

// A check for a seed: a decimal integer in [0, 2^64 - 1] (CLI11 alone wraps -1 and values beyond
// 64 bits into other seeds).
CLI::Validator Seed();

}  // namespace sage
