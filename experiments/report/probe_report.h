#pragma once
// The probe tables of `skipframe report --probe`: the pseudo-action probe's errors that the trainer
// logged at its evaluations (train.csv's probe_* columns), on D2 and in the d1 view, at given env
// steps, mean ± std over seeds, one row per task, method and step.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "experiments/report/run_results.h"
#include "experiments/report/probe_file.h"

namespace skipframe {

// The probes a run's train.csv logged: env step -> column -> value, NaN where not measured. The
// columns are the probe_* ones, d2_size and d1_size (the views' sizes when the probe was taken); a step logged
// twice (a resumed run) keeps its last row. Empty without train.csv or its probe columns; a last
// row still being written is left out.
using ProbeRows = std::map<std::int64_t, std::map<std::string, double>>;
ProbeRows read_probe_rows(const std::filesystem::path& run_directory);

// Each seed contributes its last probe at or before the step, once it has trained up to the step
// (the rule of the return tables).
// Runs without probes (no probe columns, or none measured yet) show "-". The note under the table
// names the scale the runs logged with (run.probe_scale), and a scale column appears when the
// groups differ in it; UsageError for a group whose seeds logged with different scales (as for
// probe_curves).
// `kinds` are probe_error_kinds() (empty: state_error, and pixel_error where a pixel run rendered);
// each kind gets its columns. Where some run logged the d1 view, a second table gives it (every kind
// but pixel_error: the d1 view renders nothing).
// With `probe_file` (a file name, no folder) the probes are read from that file in each run
// directory (`skipframe probe --run DIR --json > DIR/FILE`, one checkpoint each) instead of
// train.csv, its scale from the file, and the rows are the files' env steps (`steps` is not
// used: a file is one checkpoint's probe, not a probe at every later step). Seeds without the
// file are named on stderr, a line per group, and a group with none is left out. UsageError for a
// name with a folder in it, when no run has the file, and for a file that is not one checkpoint's
// probe or names another run (read_probe_file, check_probe_file_names_its_run).
std::string probe_report_table(const std::vector<CurveGroup>& runs, std::vector<std::int64_t> steps, bool markdown,
                               std::vector<std::string> kinds = {}, const std::string& probe_file = "");

// A probe file of one checkpoint: its header (read_probe_header) and its candidates as ProbeRows,
// its env step -> probe_<candidate>_<kind> and probe_d1_<candidate>_<kind> (null: NaN).
struct ProbeFile {
  ProbeFileHeader header;
  ProbeRows rows;
};
// UsageError naming the file, key and value for an --every-evaluation file (many checkpoints'
// steps), a file without candidates or header, or a value that is not a number or null.
ProbeFile read_probe_file(const std::filesystem::path& file);

// The measures the probe gives per candidate (train.csv's probe_<candidate>_<kind>): state_error,
// position_error, velocity_error, reward_error, pixel_error; and policy_distance, in probe files
// only (`skipframe probe --json`).
const std::vector<std::string>& probe_error_kinds();

// UsageError "OPTION KIND: not a measure the probe gives; allowed: ..." unless `kind` is one of them.
void check_probe_error_kind(const std::string& kind, const std::string& option);

// check_probe_error_kind, for what reads train.csv's probes: UsageError for policy_distance too,
// which the trainer does not log, naming where it is.
void check_logged_probe_kind(const std::string& kind, const std::string& option);

// The probe's trend over training as curves for plot_learning_curves: one group per run group
// and candidate (not "recorded", the zero line), its `task` "<task> <method>" (one panel each),
// each seed's probes as its points, then the d1 view's candidates, labelled "idm (D1)" (not for
// pixel_error). `kind` is one of probe_error_kinds(). Empty when no run logged a probe of that kind.
std::vector<CurveGroup> probe_curves(const std::vector<CurveGroup>& runs, const std::string& kind);

}  // namespace skipframe
