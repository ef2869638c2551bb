#include "core/util/version.h"

namespace skipframe {

const char* version() { return SKIPFRAME_VERSION; }
// git_commit() is generated at build time (cmake/write_git_commit.cmake).

}  // namespace skipframe
