#include "common/git_revision.h"

#include "sage_build_info.h"

namespace sage {

const char* GitRevision() { return SAGE_GIT_REVISION; }

}  // namespace sage
