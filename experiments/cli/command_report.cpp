// `skipframe report DIR... [--at 100000,500000] [--markdown] [--reference CSV ...] [--cost|--probe|--improvement]`: a table
// of eval return at given env steps, mean ± std over seeds, one row per task and method; with
// --cost, the runs' wall time per 1e5 training iterations instead (Table 1, cost_report.h); with
// --probe, the pseudo-action probe's errors at those steps (probe_report.h); with --improvement,
// how often a run of one method beats a run of another (improvement_report.h).
#include <fmt/format.h>

#include "core/util/env_step_text.h"
#include "experiments/report/reference_curves.h"
#include "experiments/report/run_results.h"
#include "experiments/cli/commands.h"
#include "experiments/report/cost_report.h"
#include "experiments/report/improvement_report.h"
#include "experiments/report/probe_report.h"
#include "experiments/report/report_table.h"

namespace skipframe {
namespace {

struct ReportArgs {
  std::vector<std::string> paths;
  std::string at = "100000,500000";
  bool markdown = false;
  std::vector<std::string> references;
  bool cost = false;
  bool probe = false;
  bool improvement = false;
};

void run_report(const ReportArgs& args) {
  if (args.cost) {
    fmt::print("{}", cost_table(measure_run_costs({args.paths.begin(), args.paths.end()}), args.markdown));
    return;
  }
  const std::vector<std::int64_t> steps = parse_env_step_list(args.at, "--at");
  const std::vector<CurveGroup> runs = group_runs(load_runs({args.paths.begin(), args.paths.end()}));
  if (args.probe) {
    fmt::print("{}", probe_report_table(runs, steps, args.markdown));
    return;
  }
  if (args.improvement) {
    fmt::print("{}", improvement_table(runs, steps, args.markdown));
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
  command->add_option("--at", args->at, "Env steps to report, comma-separated (e.g. 100000,500000 or 100k,500k)")
      ->capture_default_str();
  command->add_flag("--markdown", args->markdown, "Print a Markdown (GitHub) table");
  command->add_option("--reference", args->references,
                      "Peer score CSV (drq or DrQ-v2 layout) whose rows join the table for its tasks; repeatable, or comma-separated")
      ->allow_extra_args(false);
  command->add_flag("--cost", args->cost,
                    "Print the runs' wall time per 1e5 training iterations (the table1 preset's table) instead");
  command->add_flag("--probe", args->probe,
                    "Print the pseudo-action probe's errors logged in train.csv (run.probe_samples) instead");
  command->add_flag("--improvement", args->improvement,
                    "Print, for every pair of methods, how often a run of one beats a run of the other at those "
                    "steps (probability of improvement, 95% stratified bootstrap interval) instead");
  auto* cost = command->get_option("--cost");
  auto* probe = command->get_option("--probe");
  auto* improvement = command->get_option("--improvement");
  cost->excludes(probe)->excludes(improvement);
  probe->excludes(improvement);
  command->callback([args] { run_report(*args); });
}

}  // namespace skipframe
