// The version of the code that produced a result, as a key of result caches: the SHA-256 of the
// running executable, which changes with any change to the code linked into it and with nothing
// else.
#pragma once

#include <string>

namespace sage {

// "sha256:<hex>" of /proc/self/exe (the binary as it was started, even if rebuilt since), or
// "git:<revision>" where that cannot be read. Reads the whole binary: call it once per run.
std::string ExecutableCodeVersion();

}  // namespace sage
