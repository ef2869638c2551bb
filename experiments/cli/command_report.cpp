// `skipframe report DIR... [--at 100000,500000] [--markdown] [--reference CSV ...]
// [--by KEY ...] [--cost|--probe|--improvement|--iqm|--transfer FILE]`: a table of eval return at
// given env steps (by default the runs' last evaluation step and a few earlier ones), mean ± std
// over seeds, one row per task and method; with --cost, the runs' wall time per 1e5 training
// iterations instead (Table 1, cost_report.h), leaving out the runs too short to measure; with
// --probe, the pseudo-action probe's errors at those steps, on D2 and on D1 (probe_report.h;
// --probe-error picks the errors); with --improvement, how often a run of one method beats a run
// of another (improvement_report.h); with --iqm, each method's interquartile mean of normalised
// returns across tasks (iqm_report.h); with --transfer FILE, the probe files' D1-to-D2 transfer of
// each label (transfer_report.h); with --probe --probe-file FILE, the probe tables from the probe
// files kept in the run directories. --by separates the runs of a method by a setting's value
// (run_results.h, group_runs).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "core/util/env_step_text.h"
#include "experiments/report/reference_curves.h"
#include "experiments/report/run_results.h"
#include "experiments/cli/commands.h"
#include "experiments/report/cost_report.h"
#include "experiments/report/improvement_report.h"
#include "experiments/report/iqm_report.h"
#include "experiments/report/probe_report.h"
#include "experiments/report/report_table.h"
#include "experiments/report/transfer_report.h"

namespace skipframe {
namespace {

struct ReportArgs {
  std::vector<std::string> paths;
  std::string at;
  bool at_given = false;  // without --at: default_report_steps
  bool markdown = false;
  std::vector<std::string> references;
  std::vector<std::string> by;  // settings that separate runs into groups
  bool cost = false;
  bool probe = false;
  std::vector<std::string> probe_errors;  // with --probe: which errors (probe_error_kinds())
  std::string probe_file;                 // with --probe: read from this probe file in each run directory
  bool probe_file_given = false;          // --probe-file "" is refused, not taken for train.csv
  bool improvement = false;
  bool iqm = false;
  std::string transfer;  // with --transfer: the probe file's name in each run directory
  bool transfer_given = false;  // --transfer "" is refused, not taken for no --transfer
};

void run_report(const ReportArgs& args) {
  if (args.cost) {
    const RunCostMeasurements measured = measure_run_costs({args.paths.begin(), args.paths.end()});
    for (const SkippedCostRun& skipped : measured.too_short) {
      spdlog::warn("skipping {}: {}", skipped.directory.string(), skipped.reason);
    }
    fmt::print("{}", cost_table(measured.runs, args.markdown));
    return;
  }
  // A malformed --at is refused before any run is read.
  std::vector<std::int64_t> steps;
  if (args.at_given) steps = parse_env_step_list(args.at, "--at");
  const std::vector<CurveGroup> runs = group_runs(load_runs({args.paths.begin(), args.paths.end()}), args.by);
  if (args.transfer_given) {
    fmt::print("{}", transfer_report_table(runs, args.transfer, args.markdown));
    return;
  }
  if (args.probe_file_given) {
    // A file is one checkpoint's probe: its rows are at the files' env steps.
    fmt::print("{}", probe_report_table(runs, steps, args.markdown, args.probe_errors, args.probe_file));
    return;
  }
  if (!args.at_given) steps = default_report_steps(runs);
  if (args.probe) {
    fmt::print("{}", probe_report_table(runs, steps, args.markdown, args.probe_errors));
    return;
  }
  if (args.improvement) {
    fmt::print("{}", improvement_table(runs, steps, args.markdown));
    return;
  }
  if (args.iqm) {
    fmt::print("{}", iqm_table(runs, steps, args.markdown));
    return;
  }
  const std::vector<CurveGroup> references = load_reference_files(reference_paths(args.references));
  fmt::print("{}", report_table(runs, references, steps, args.markdown));
}

}  // namespace

void add_report_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("report", "Print a table of eval return at given env steps, over seeds");
  auto args = std::make_shared<ReportArgs>();
  command->add_option("paths", args->paths, "Run directories or folders holding runs (searched recursively)")
      ->required();
  CLI::Option* at = command->add_option("--at", args->at,
                      "Env steps to report, comma-separated (e.g. 100000,500000 or 100k,500k); default: the runs' "
                      "last evaluation step and up to 4 evenly spaced earlier ones");
  command->add_flag("--markdown", args->markdown, "Print a Markdown (GitHub) table");
  command->add_option("--reference", args->references,
                      "Peer score CSV (drq or DrQ-v2 layout) whose rows join the table for its tasks; repeatable, or comma-separated")
      ->allow_extra_args(false);
  command->add_option("--by", args->by, kSeparateByHelp)->allow_extra_args(false);
  command->add_flag("--cost", args->cost,
                    "Print the runs' wall time per 1e5 training iterations (the table1 preset's table) instead; runs "
                    "too short to measure are named on stderr and left out");
  command->add_flag("--probe", args->probe,
                    "Print the pseudo-action probe's errors logged in train.csv (run.probe_samples) instead");
  command->add_option("--probe-error", args->probe_errors,
                      "With --probe: the errors to show, comma-separated: state_error (default; and pixel_error for "
                      "pixel runs), position_error, velocity_error, reward_error, pixel_error; with --probe-file also "
                      "policy_distance")
      ->delimiter(',')
      ->allow_extra_args(false)
      ->needs(command->get_option("--probe"));
  command
      ->add_option("--probe-file", args->probe_file,
                   "With --probe: read each run's probe from this file in its directory (`skipframe probe --run DIR "
                   "--json > DIR/FILE`) instead of train.csv, at the files' env steps")
      ->needs(command->get_option("--probe"))
      ->excludes(at);
  command->add_flag("--improvement", args->improvement,
                    "Print, for every pair of methods, how often a run of one beats a run of the other at those "
                    "steps (probability of improvement, 95% stratified bootstrap interval) instead");
  command->add_flag("--iqm", args->iqm,
                    "Print each method's interquartile mean of normalised returns (return / the task's maximum) "
                    "across tasks at those steps, with a 95% stratified bootstrap interval, instead");
  command->add_option("--transfer", args->transfer,
                      "Print each label's transfer from D1 to D2 (its D1, held-window and D2 errors, in states and "
                      "in actions) from this probe file in each run directory (`skipframe probe --run DIR --samples 1024 "
                      "--json > DIR/FILE`) instead; runs without it are named on stderr and left out");
  auto* cost = command->get_option("--cost");
  auto* probe = command->get_option("--probe");
  auto* improvement = command->get_option("--improvement");
  auto* iqm = command->get_option("--iqm");
  cost->excludes(probe)->excludes(improvement)->excludes(iqm);
  probe->excludes(improvement)->excludes(iqm);
  improvement->excludes(iqm);
  auto* transfer = command->get_option("--transfer");
  // One checkpoint a file: no steps; and no peers, who have no probe files.
  for (auto* other : {cost, probe, improvement, iqm, at, command->get_option("--reference")}) transfer->excludes(other);
  command->get_option("--by")->excludes(cost);  // the cost table groups by task, method and variant alone
  command->callback([args, at, transfer, probe_file = command->get_option("--probe-file")] {
    args->at_given = at->count() > 0;
    args->transfer_given = transfer->count() > 0;
    args->probe_file_given = probe_file->count() > 0;
    run_report(*args);
  });
}

}  // namespace skipframe
