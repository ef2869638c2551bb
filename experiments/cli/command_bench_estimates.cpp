// `skipframe bench estimates RUN_DIR... [--costs FILE] [--json] [--out FILE] [--markdown]`: each
// finished run's estimated time (what `presets` and `sweep` would have said, from the same cost
// table) beside the wall time it took, and their ratio (experiments/bench/estimate_check.h).
#include <fmt/format.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "core/util/atomic_file.h"
#include "core/util/machine_description.h"
#include "core/util/text_table.h"
#include "experiments/bench/estimate_check.h"
#include "experiments/bench/machine_cost_table.h"
#include "experiments/cli/commands.h"
#include "experiments/report/run_results.h"

namespace skipframe {
namespace {

struct BenchEstimatesArgs {
  std::vector<std::string> paths;
  std::string costs;
  bool json = false;
  bool markdown = false;
  std::string out;
};

std::string minutes_text(double seconds) { return fmt::format("{:.1f}", seconds / 60.0); }

void run_bench_estimates(const BenchEstimatesArgs& args) {
  // The runs first: a wrong path fails before a cost table is measured.
  const std::vector<std::filesystem::path> runs_found =
      find_run_directories(std::vector<std::filesystem::path>(args.paths.begin(), args.paths.end()));
  const ChosenCostTable chosen = choose_cost_table(args.costs);
  const EstimateChecks checks = check_estimates(runs_found, chosen.table);
  const std::string here = describe_machine();
  nlohmann::ordered_json report;
  report["cost_table"] = chosen.table.file.string();
  report["cost_table_source"] = chosen.source;
  report["machine"] = here;
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  std::vector<std::vector<std::string>> rows;
  double estimated = 0.0, measured = 0.0, worst = 1.0;
  for (const EstimateCheck& check : checks.runs) {
    estimated += check.estimated_s;
    measured += check.measured_s;
    worst = std::max({worst, check.ratio(), 1.0 / check.ratio()});
    nlohmann::ordered_json entry;
    entry["run"] = check.directory.string();
    entry["task"] = check.task;
    entry["method"] = check.method;
    entry["obs"] = check.obs;
    entry["env_steps"] = check.env_steps;
    entry["threads"] = check.threads;
    entry["machine"] = check.machine;
    entry["same_machine"] = check.machine == here;
    entry["estimated_s"] = check.estimated_s;
    entry["measured_s"] = check.measured_s;
    entry["measured_over_estimated"] = check.ratio();
    runs.push_back(entry);
    rows.push_back({check.directory.filename().string(), check.obs, std::to_string(check.env_steps),
                    std::to_string(check.threads), minutes_text(check.estimated_s), minutes_text(check.measured_s),
                    fmt::format("{:.2f}", check.ratio()), check.machine == here ? "this one" : check.machine});
  }
  report["runs"] = runs;
  report["skipped"] = checks.skipped;
  report["total_estimated_s"] = estimated;
  report["total_measured_s"] = measured;
  report["worst_factor"] = worst;
  if (!args.out.empty()) write_file_atomically(args.out, report.dump(2) + "\n");
  if (args.json) {
    fmt::print("{}\n", report.dump(2));
    return;
  }
  rows.push_back({"all", "", "", "", minutes_text(estimated), minutes_text(measured),
                  fmt::format("{:.2f}", measured / estimated), ""});
  fmt::print("{}", format_table({"run", "obs", "env steps", "threads", "estimated min", "measured min",
                                 "measured / estimated", "machine"},
                                rows,
                                {ColumnAlign::Left, ColumnAlign::Left, ColumnAlign::Right, ColumnAlign::Right,
                                 ColumnAlign::Right, ColumnAlign::Right, ColumnAlign::Right, ColumnAlign::Left},
                                args.markdown ? TableStyle::Markdown : TableStyle::Plain));
  fmt::print("\nWorst run: off by {:.2f}x. Wall minutes; the estimates are at the table's {} thread(s), from the cost "
             "table {}.\n",
             worst, chosen.table.threads, chosen.source);
  for (const std::string& skipped : checks.skipped) fmt::print("skipped {}\n", skipped);
}

}  // namespace

void add_bench_estimates_command(CLI::App& bench) {
  CLI::App* command = bench.add_subcommand(
      "estimates", "Set finished runs' wall time beside what `presets` and `sweep` estimate for them");
  auto args = std::make_shared<BenchEstimatesArgs>();
  command->add_option("paths", args->paths, "Run directories, or folders holding them")->required();
  command->add_option("--costs", args->costs, "Cost table (default: this machine's, as `presets`; `shipped`: the "
                                              "project's)");
  command->add_flag("--json", args->json, "Print one JSON object");
  command->add_flag("--markdown", args->markdown, "Print a Markdown table");
  command->add_option("--out", args->out, "Also write the JSON to this file");
  command->callback([args] { run_bench_estimates(*args); });
}

}  // namespace skipframe
