// Reading an input file the one way every reader does: regular files only, within a size limit,
// so a named pipe, a device or a directory is a one-line error instead of a hang or endless read.
#pragma once

#include <cstdint>
#include <string>

namespace sage {

// Text inputs (scenarios, configs, plan and scene files) are far below this.
inline constexpr uintmax_t kMaxTextInputBytes = uintmax_t{256} << 20;
// Binary and data inputs (checkpoints, data tables, caches).
inline constexpr uintmax_t kMaxDataInputBytes = uintmax_t{8} << 30;

// Throws InputError "<path>: <what>" unless `path` names an existing regular file of at most
// `max_bytes` (symbolic links are followed). What: "cannot open file: no such file", "is a
// directory", "is a named pipe, not a regular file", "is a device ...", "is N bytes, more than the
// limit M".
void CheckInputFile(const std::string& path, uintmax_t max_bytes);

// CheckInputFile, then the whole file; InputError "<path>: cannot read file" on a read error.
std::string ReadInputFile(const std::string& path, uintmax_t max_bytes = kMaxTextInputBytes);

}  // namespace sage
