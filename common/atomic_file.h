// Atomic file output for scenarios and scenes: readers see either the old file or the complete
// new one, never a half-written file (write to a temporary in the same folder, then rename).
#pragma once

#include <string>

namespace sage {

// Throws std::runtime_error("<path>: cannot write: <reason>") on failure; no temporary is left.
void WriteFileAtomically(const std::string& path, const std::string& contents);

}  // namespace sage
