#include "common/number_format.h"

#include <cstdio>

namespace sage {

void AppendNumber(std::string& out, double value) {
  char buffer[32];
  const int n = std::snprintf(buffer, sizeof(buffer), "%.6g", value);
  out.append(buffer, n);
}

std::string FormatNumber(double value) {
  std::string out;
  AppendNumber(out, value);
  return out;
}

}  // namespace sage
