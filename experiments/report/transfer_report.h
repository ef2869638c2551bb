#pragma once
// The tables of `skipframe report --transfer FILE`: how a label (the IDM's) carries over from D1 to
// D2, read from the `transfer` of the probe files (`skipframe probe --run DIR --json > DIR/FILE`)
// kept in each run directory. Per task, method and label, over the seeds that have the file: the
// label's D1 error, its error on the held windows and its D2 distance from `best` (means over
// seeds), each seed's ratios between them (min-max), and the share of the D1-to-D2 gap that the
// held windows leave to the switching windows, (D2 - held) / (D2 - D1): of the means where
// D1 < held < D2 there, with the seeds' own shares beside it. One table in states (each coordinate
// in the D2 view's scale), one in actions (docs/probe.md, "From D1 to D2").
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "experiments/report/probe_file.h"
#include "experiments/report/run_results.h"

namespace skipframe {

// One seed's transfer measures of one label, from its probe file; held values are NaN where the
// probe measured no held windows (pixel runs, frame stacks, completed stores).
struct TransferMeasures {
  double d1_state = 0.0, held_state = 0.0, d2_state_from_best = 0.0;
  double d1_action = 0.0, held_action = 0.0, d2_action_from_best = 0.0;
};

// A probe file of one checkpoint: what it probed, and its `transfer` label by label.
struct ProbeTransfer {
  ProbeFileHeader header;
  std::vector<std::pair<std::string, TransferMeasures>> labels;  // sorted by label name
};

// Reads `file`. UsageError naming the file, the key and its value when it is not a probe file of
// one checkpoint (`transfer` missing, or a header field: read_probe_header) or a measure is not a
// finite number >= 0. A `transfer` of null (no label to transfer: agents without an IDM, or
// `probe --no-best`) gives no labels.
ProbeTransfer read_probe_transfer(const std::filesystem::path& file);

// The two tables. `file_name` is a file name (no folder) looked up in each seed's run directory.
// Seeds without it, or without a label their group's other seeds have, are named on stderr (a
// line per group) and left out of that row. UsageError for a file name with a folder in it, when
// no run has the file, when a file names another task, method or seed than its run's, when one
// group's seeds were probed at different env steps or sample counts, or when the files were probed
// in different scales (their means would mix two measures).
std::string transfer_report_table(const std::vector<CurveGroup>& runs, const std::string& file_name, bool markdown);

}  // namespace skipframe
