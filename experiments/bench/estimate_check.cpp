#include "experiments/bench/estimate_check.h"

#include <fmt/format.h>

#include "core/util/config.h"
#include "core/util/errors.h"
#include "experiments/report/run_results.h"
#include "experiments/sweep/run_plan.h"

namespace skipframe {

EstimateChecks check_estimates(const std::vector<std::filesystem::path>& directories, const CostTable& table) {
  EstimateChecks checks;
  for (const std::filesystem::path& directory : directories) {
    const std::optional<RunSummary> summary = read_run_summary(directory / "summary.json");
    if (!summary || !(summary->wall_s > 0.0)) {
      checks.skipped.push_back(fmt::format("{}: not finished (no summary.json with its wall time)", directory.string()));
      continue;
    }
    std::vector<PlannedRun> planned;
    try {  // a run this binary cannot cost (an older config, a task the table lacks) is named, not fatal
      planned = plan_runs({PresetRun{directory.filename().string(), Config::load_file(directory / "config.toml")}}, &table);
    } catch (const UsageError& error) {
      checks.skipped.push_back(fmt::format("{}: cannot be estimated: {}", directory.string(), error.what()));
      continue;
    }
    const PlannedRun& run = planned.front();
    EstimateCheck check;
    check.directory = directory;
    check.task = run.prepared.settings.task;
    check.method = run.prepared.settings.method;
    check.obs = run.prepared.settings.obs;
    check.env_steps = run.prepared.settings.env_steps;
    check.threads = summary->threads > 0 ? summary->threads : run.prepared.settings.threads;
    check.machine = summary->machine;
    check.estimated_s = run.cost->total_s();
    check.measured_s = summary->wall_s;
    checks.runs.push_back(check);
  }
  if (checks.runs.empty()) {
    usage_error("none of the {} run(s) under the paths given has finished, so no estimate can be checked",
                checks.skipped.size());
  }
  return checks;
}

}  // namespace skipframe
