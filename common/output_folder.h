// The folder a program writes its outputs into, checked before any work starts: a run that
// would fail at its first write after minutes of data generation fails at once instead.
#pragma once

#include <string>

namespace sage {

// Creates `path` (and its parents) when missing and checks that it is a directory this process
// can write into. Throws InputError("<what> <path>: <reason>") otherwise: the path is a file,
// cannot be created (a missing or read-only parent), or is not writable.
void CreateOutputFolder(const std::string& path, const std::string& what);

}  // namespace sage
