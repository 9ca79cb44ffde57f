// The one exception type of the data pipeline: malformed dataset files, missing
// files, bad specs and unreadable caches. Its message is one line,
// `<file>:<line>: <what>` for data rows.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace sage {

class DataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "<file>:<line>: <what>" -- the message of an error in one data row.
std::string RowErrorMessage(const std::string& file, std::size_t line, const std::string& what);

[[noreturn]] void ThrowRowError(const std::string& file, std::size_t line, const std::string& what);

}  // namespace sage
