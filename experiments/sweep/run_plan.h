#pragma once
// A preset's runs checked and costed before anything runs: `presets`, `sweep` and `sweep --slurm`
// all start here, so a preset with a bad key or value fails before the first run starts.
#include <optional>
#include <vector>

#include "experiments/sweep/cost_model.h"
#include "experiments/sweep/preset.h"
#include "experiments/run/training_run.h"

namespace skipframe {

struct PlannedRun {
  PresetRun run;          // name and settings as the preset gives them
  PreparedRun prepared;   // every setting resolved (what the run's config.toml will say)
  std::optional<RunCost> cost;  // when a cost table was given
};

// prepare_run on every run (UsageError naming the run on the first that cannot run), plus its
// estimated cost when `costs` is given. Runs that differ only in their seed are prepared once.
std::vector<PlannedRun> plan_runs(const std::vector<PresetRun>& runs, const CostTable* costs);

// Sum of the runs' estimated CPU hours (0 when they have no cost).
double total_cpu_hours(const std::vector<PlannedRun>& runs, const CostTable& costs);

}  // namespace skipframe
