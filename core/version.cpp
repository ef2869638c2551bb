#include "core/version.h"

namespace skipframe {

const char* version() { return SKIPFRAME_VERSION; }
const char* git_commit() { return SKIPFRAME_GIT_COMMIT; }

}  // namespace skipframe
