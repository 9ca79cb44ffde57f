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

}  // namespace sage
