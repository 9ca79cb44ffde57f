#include "sage_core/data/data_error.h"

namespace sage {

std::string RowErrorMessage(const std::string& file, std::size_t line, const std::string& what) {
  return file + ":" + std::to_string(line) + ": " + what;
}

void ThrowRowError(const std::string& file, std::size_t line, const std::string& what) {
  throw DataError(RowErrorMessage(file, line, what));
}

}  // namespace sage
