// The contract every fuzz target checks: a reader either accepts its input or refuses it with a
// sage::InputError of one line; any other exception, a crash or a sanitizer report is a finding.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "common/input_error.h"

namespace sage::fuzz {

inline std::string Text(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

[[noreturn]] inline void Finding(const char* what, const std::string& message) {
  std::fprintf(stderr, "FINDING: %s: %s\n", what, message.c_str());
  std::abort();
}

// Runs `read`; an InputError must be one non-empty line, anything else thrown is a finding.
template <class Read>
void ExpectAcceptedOrRefused(Read&& read) {
  try {
    read();
  } catch (const InputError& e) {
    const std::string message = e.what();
    if (message.empty() || message.find('\n') != std::string::npos) {
      Finding("an InputError that is not one line", message);
    }
  } catch (const std::exception& e) {
    Finding("an exception other than InputError", e.what());
  }
}

}  // namespace sage::fuzz
