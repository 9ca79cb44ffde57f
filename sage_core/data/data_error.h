// The one exception type of the data pipeline: malformed dataset files, missing
// files, bad specs and unreadable caches. Its message is one line,
// `<file>:<line>: <what>` for data rows.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

#include "common/input_error.h"

namespace sage {

class DataError : public InputError {
 public:
  using InputError::InputError;
};

// "<file>:<line>: <what>" -- the message of an error in one data row.
std::string RowErrorMessage(const std::string& file, std::size_t line, const std::string& what);

[[noreturn]] void ThrowRowError(const std::string& file, std::size_t line, const std::string& what);

}  // namespace sage
