#pragma once
// The machine's load, recorded beside every benchmark: wall times on a shared machine mean little
// without it.
namespace skipframe {

// The 1-minute load average (runnable threads), or -1 where the system cannot tell.
double load_average_1min();

}  // namespace skipframe
