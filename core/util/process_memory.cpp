#include "core/util/process_memory.h"

#include <sys/resource.h>

#include <sstream>
#include <string>

#include "core/util/proc_field.h"

namespace skipframe {
namespace {

// The value of a "Key:   123 kB" line, in bytes; -1 when the file or key is missing.
std::int64_t read_kib_field(const char* path, const std::string& key) {
  std::istringstream fields(proc_field(path, key));
  std::int64_t kib = -1;
  fields >> kib;
  return kib < 0 ? -1 : kib * 1024;
}

}  // namespace

std::int64_t peak_rss_bytes() {
  const std::int64_t from_proc = read_kib_field("/proc/self/status", "VmHWM");
  if (from_proc >= 0) return from_proc;
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<std::int64_t>(usage.ru_maxrss) * 1024;  // kilobytes on Linux
}

std::int64_t current_rss_bytes() {
  const std::int64_t bytes = read_kib_field("/proc/self/status", "VmRSS");
  return bytes < 0 ? 0 : bytes;
}

std::int64_t available_memory_bytes() { return read_kib_field("/proc/meminfo", "MemAvailable"); }

}  // namespace skipframe
