#pragma once
// Version and commit baked in at configure time, recorded in every run's summary.
namespace skipframe {

const char* version();
const char* git_commit();

}  // namespace skipframe
