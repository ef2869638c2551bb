#pragma once
// The tables of `skipframe report --transfer FILE`: how a label (the IDM's) carries over from D1 to
// D2, read from the `transfer` of the probe files (`skipframe probe --run DIR --json > DIR/FILE`)
// kept in each run directory. Per task, method and label, over the seeds that have the file: the
// label's D1 error, its error on the held windows and its D2 distance from `best` (means over
// seeds), each seed's ratios between them (min-max), and the share of the D1-to-D2 gap that the
// held windows leave to the switching windows: (D2 - held) / (D2 - D1) of the means, where
// D1 < held < D2. One table in states (the probe's D2 scale), one in actions (docs/probe.md, "From
// D1 to D2").
#include <filesystem>
#include <string>
#include <vector>

#include "experiments/report/run_results.h"

namespace skipframe {

// One seed's transfer measures of one label, from its probe file; held values are NaN where the
// probe measured no held windows (pixel runs, frame stacks, completed stores).
struct TransferMeasures {
  double d1_state = 0.0, held_state = 0.0, d2_state_from_best = 0.0;
  double d1_action = 0.0, held_action = 0.0, d2_action_from_best = 0.0;
};

// A probe file's `transfer`, label by label, with its `scale`, `samples` and `env_steps`.
struct ProbeTransfer {
  std::string scale;
  long long samples = 0;
  long long env_steps = 0;
  std::vector<std::pair<std::string, TransferMeasures>> labels;  // in the file's order
};

// Reads `file`; UsageError naming the file and the key when it is not the probe's JSON (`transfer`
// missing or not an object, a measure not a number). A `transfer` of null (no label to transfer:
// agents without an IDM) gives no labels.
ProbeTransfer read_probe_transfer(const std::filesystem::path& file);

// The two tables. `file_name` is looked up in each seed's run directory; runs without it are
// named on stderr (a line per group) and left out. UsageError when no run has it, or when one
// group's seeds were probed in different scales (their means would mix two measures).
std::string transfer_report_table(const std::vector<CurveGroup>& runs, const std::string& file_name, bool markdown);

}  // namespace skipframe
