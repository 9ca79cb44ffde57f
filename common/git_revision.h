// The git revision this binary was built from, recorded in every log, checkpoint and table so
// that each result names the code that produced it.
#pragma once

namespace sage {

// The commit hash at build time ("unknown" outside a git checkout; "-dirty" when the work tree
// had uncommitted changes).
const char* GitRevision();

}  // namespace sage
