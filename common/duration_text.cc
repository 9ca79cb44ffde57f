#include "common/duration_text.h"

#include <cmath>
#include <cstdio>

namespace sage {

std::string DurationText(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  char buffer[32];
  if (seconds >= 3600) {
    std::snprintf(buffer, sizeof(buffer), "%.1f h", seconds / 3600);
  } else if (seconds >= 60) {
    std::snprintf(buffer, sizeof(buffer), "%.1f min", seconds / 60);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%.0f s", seconds);
  }
  return buffer;
}

}  // namespace sage
