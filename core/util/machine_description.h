#pragma once
// One line naming the machine a measurement was made on, for the header of a measured table:
// costs measured on one machine are off by 2-3x on another (docs/benchmarks.md, "A slower machine").
#include <string>

namespace skipframe {

// "<CPU model>, <N> hardware threads, <widest vector unit>, <memory> GiB", from /proc/cpuinfo and
// /proc/meminfo; the parts a system does not tell are left out.
std::string describe_machine();

}  // namespace skipframe
