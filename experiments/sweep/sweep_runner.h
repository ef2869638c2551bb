#pragma once
// Runs a sweep's runs as child processes of the program, at most `jobs` at a time.
//
// Each child runs in its own process group with stdin from /dev/null and stdout and stderr into
// its log (DIR/<run>/log.txt; a fresh run's goes to DIR/logs/<run>.log first and is moved there
// when it ends, since `train --out` wants an empty directory). A failed run does not stop the
// others. SIGINT and SIGTERM (Ctrl-C) stop starting runs and send SIGTERM to every child's
// group, then SIGKILL to what is left after a grace period; the stopped runs continue from their
// checkpoints with the next sweep.
#include <string>
#include <vector>

#include "experiments/sweep/sweep_plan.h"

namespace skipframe {

struct SweepOutcome {
  int finished = 0;     // ran to the end now
  int skipped = 0;      // finished earlier
  int elsewhere = 0;    // skipped: another process was training them
  int failed = 0;
  bool interrupted = false;  // stopped by a signal
  int signal = 0;
};

// Prints one progress line per run as it ends. `grace_s`: how long children get after SIGTERM to
// finish the agent step or evaluation they are in and write their checkpoint, before SIGKILL.
SweepOutcome run_sweep(const std::vector<SweepRun>& runs, int jobs, double grace_s = 120.0);

}  // namespace skipframe
