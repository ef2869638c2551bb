#pragma once
// One "name: value" line of a Linux /proc file (/proc/self/status, /proc/meminfo, /proc/cpuinfo).
#include <string>

namespace skipframe {

// The value, trimmed, of the first line whose name (the text before its colon, trailing blanks
// dropped) is `name`; "" when the file or the line is missing.
std::string proc_field(const char* path, const std::string& name);

}  // namespace skipframe
