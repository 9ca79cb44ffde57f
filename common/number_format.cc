#include "common/number_format.h"

#include <charconv>

namespace sage {

void AppendNumber(std::string& out, double value) {
  // std::to_chars with a precision prints exactly what printf's "%.6g" does in the C locale, at
  // a fraction of its cost (no format parsing, no locale): the log lines of every tick.
  char buffer[32];
  const std::to_chars_result r =
      std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::general, 6);
  out.append(buffer, r.ptr);
}

std::string FormatNumber(double value) {
  std::string out;
  AppendNumber(out, value);
  return out;
}

}  // namespace sage
