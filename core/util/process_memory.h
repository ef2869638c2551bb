#pragma once
// Memory figures of this process and machine, from /proc (Linux): the benchmarks report peak RSS,
// and whatever is about to allocate gigabytes checks what is available first, so that a setting
// that cannot fit fails with a message instead of being OOM-killed hours into a run.
#include <cstdint>

namespace skipframe {

// VmHWM: the most resident memory this process has had. getrusage's ru_maxrss if /proc is absent.
std::int64_t peak_rss_bytes();
// VmRSS: resident memory now; 0 if unknown.
std::int64_t current_rss_bytes();
// MemAvailable from /proc/meminfo: what can be allocated without swapping; -1 if unknown.
std::int64_t available_memory_bytes();

}  // namespace skipframe
