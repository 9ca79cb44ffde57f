// Human-readable durations for the progress lines of long-running programs ("42 s", "3.5 min",
// "1.2 h"), so every ETA reads the same.
#pragma once

#include <string>

namespace sage {

std::string DurationText(double seconds);

}  // namespace sage
