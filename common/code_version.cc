#include "common/code_version.h"

#include <exception>

#include "common/git_revision.h"
#include "common/hash.h"

namespace sage {

std::string ExecutableCodeVersion() {
  try {
    return "sha256:" + Sha256File("/proc/self/exe");
  } catch (const std::exception&) {
    // Not Linux, or /proc not mounted: the build's revision is the best remaining key.
    return std::string("git:") + GitRevision();
  }
}

}  // namespace sage
