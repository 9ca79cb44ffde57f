// The one compact text form of numbers in logs, CSV files and error messages: six significant
// digits ("%.6g", what a default std::ostream prints), deterministic across runs.
#pragma once

#include <string>

namespace sage {

std::string FormatNumber(double value);
// Appends FormatNumber(value) without a temporary string (the per-tick log lines).
void AppendNumber(std::string& out, double value);

}  // namespace sage
