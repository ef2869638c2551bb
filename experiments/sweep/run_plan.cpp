#include "experiments/sweep/run_plan.h"

#include <map>
#include <memory>

#include "agents/api/method_spec.h"
#include "agents/api/relabeler_registry.h"
#include "core/util/errors.h"
#include "envs/dmc_env.h"

namespace skipframe {
namespace {

// The spec's episode length and state size do not depend on the observation kind; a state env
// needs no renderer, so it is cheap to make.
const EnvSpec& spec_of(const std::string& task, std::map<std::string, EnvSpec>& cache) {
  auto found = cache.find(task);
  if (found == cache.end()) found = cache.emplace(task, make_env(task, EnvOptions{})->spec()).first;
  return found->second;
}

}  // namespace

std::vector<PlannedRun> plan_runs(const std::vector<PresetRun>& runs, const CostTable* costs) {
  std::vector<PlannedRun> planned;
  std::map<std::string, PlannedRun> by_settings;  // settings without the seed -> a planned run
  static std::map<std::string, EnvSpec> specs;  // for the process: a model compiles in tens of ms
  for (const PresetRun& run : runs) {
    Config unseeded = run.config;
    unseeded.erase("run.seed");
    const std::string key = unseeded.to_toml();
    auto found = by_settings.find(key);
    if (found == by_settings.end()) {
      PlannedRun entry;
      try {
        entry.prepared = prepare_run(run.config);
      } catch (const UsageError& error) {
        usage_error("run {}: {}", run.name, error.what());
      }
      if (costs != nullptr) {
        const TrainerSettings& s = entry.prepared.settings;
        const MethodSpec method = method_spec_for(s);
        entry.cost = estimate_run_cost(s, entry.prepared.config, spec_of(s.task, specs), method,
                                       relabeler_needs(method.relabeler), *costs);
      }
      found = by_settings.emplace(key, std::move(entry)).first;
    }
    PlannedRun entry = found->second;
    entry.run = run;
    const int seed = static_cast<int>(run.config.get_int("run.seed"));
    entry.prepared.settings.seed = seed;
    entry.prepared.config.set_int("run.seed", seed);
    planned.push_back(std::move(entry));
  }
  return planned;
}

double total_cpu_hours(const std::vector<PlannedRun>& runs, const CostTable& costs) {
  double hours = 0.0;
  for (const PlannedRun& run : runs) {
    if (run.cost) hours += run.cost->cpu_hours(costs.threads);
  }
  return hours;
}

}  // namespace skipframe
