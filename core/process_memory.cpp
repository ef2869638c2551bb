#include "core/process_memory.h"

#include <sys/resource.h>

#include <fstream>
#include <sstream>
#include <string>

namespace skipframe {
namespace {

// The value of a "Key:   123 kB" line, in bytes; -1 when the file or key is missing.
std::int64_t read_kib_field(const char* path, const std::string& key) {
  std::ifstream file(path);
  std::string line;
  while (std::getline(file, line)) {
    if (line.compare(0, key.size(), key) == 0 && line.size() > key.size() && line[key.size()] == ':') {
      std::istringstream fields(line.substr(key.size() + 1));
      std::int64_t kib = -1;
      fields >> kib;
      return kib < 0 ? -1 : kib * 1024;
    }
  }
  return -1;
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
