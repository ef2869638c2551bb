#pragma once
// The version, and the commit the binary was built from ("-dirty" when tracked files differed from
// it, "unknown" outside a git checkout), recorded in every run's summary.
namespace skipframe {

const char* version();
const char* git_commit();

}  // namespace skipframe
