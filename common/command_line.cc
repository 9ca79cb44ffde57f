#include "common/command_line.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>

namespace sage {
namespace {

// CLI11 ends some messages with a newline or adds a second line; the contract is one line.
std::string OneLine(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

// A non-empty run of at most `max_digits` decimal digits (no sign, point or exponent).
bool IsDigits(const std::string& text, size_t max_digits) {
  if (text.empty() || text.size() > max_digits) return false;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
  }
  return true;
}

CLI::Validator FiniteAbove(bool allow_zero) {
  return CLI::Validator(
      [allow_zero](std::string& text) -> std::string {
        std::istringstream in(text);
        double value = 0.0;
        in >> value;
        if (in.fail() || !in.eof() || !std::isfinite(value) || value < 0.0 ||
            (value == 0.0 && !allow_zero)) {
          return std::string(allow_zero ? "must be a non-negative number, not "
                                        : "must be a positive number, not ") +
                 text;
        }
        return {};
      },
      allow_zero ? "NON-NEGATIVE" : "POSITIVE");
}

}  // namespace

std::optional<int> ParseCommandLine(CLI::App& app, int argc, const char* const* argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    const std::string program =
        argc > 0 && argv[0] != nullptr ? std::filesystem::path(argv[0]).filename().string() : "";
    std::fprintf(stderr, "%s: %s\n", program.c_str(), OneLine(e.what()).c_str());
    return kExitBadInput;
  }
  return std::nullopt;
}

CLI::Validator PositiveFinite() { return FiniteAbove(false); }
CLI::Validator NonNegativeFinite() { return FiniteAbove(true); }

CLI::Validator ThreadCount() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const std::string bad = "must be an integer from 0 (all cores) to " +
                                std::to_string(kMaxThreads) + ", not " + text;
        return IsDigits(text, 4) && std::stoi(text) <= kMaxThreads ? std::string() : bad;
      },
      "0-" + std::to_string(kMaxThreads));
}

CLI::Validator Seed() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const std::string bad = "must be an integer in [0, 18446744073709551615], not " + text;
        if (!IsDigits(text, 20)) return bad;
        // 20 digits: compare with 2^64 - 1 as text (same length, so lexicographic is numeric).
        if (text.size() == 20 && text > "18446744073709551615") return bad;
        return {};
      },
      "UINT64");
}

}  // namespace sage
