#pragma once
// How far the estimates of `presets` and `sweep` are from what finished runs took: `skipframe
// bench estimates RUN_DIR...`. Each run's config.toml is costed again with the cost table
// (experiments/sweep/cost_model.h) and set beside the wall time its summary.json records.
//
// Wall time against the estimate, which is at the table's thread count (1 by default): a run
// trained on more threads is compared as a user reads the estimate, and is faster than it says by
// what the extra threads bought (LibTorch's speed-up, well under the thread count for these sizes).
#include <filesystem>
#include <string>
#include <vector>

#include "experiments/sweep/cost_model.h"

namespace skipframe {

struct EstimateCheck {
  std::filesystem::path directory;
  std::string task, method, obs;
  std::int64_t env_steps = 0;
  int threads = 1;
  std::string machine;       // where it finished (summary.json)
  double estimated_s = 0.0;  // the estimate, at the table's threads
  double measured_s = 0.0;   // summary.json's wall_s
  double ratio() const { return measured_s / estimated_s; }
};

struct EstimateChecks {
  std::vector<EstimateCheck> runs;
  std::vector<std::string> skipped;  // "DIR: why" for runs not finished or not measured
};

// Each of `directories` (find_run_directories' run directories); a run that is not finished or
// cannot be costed goes to `skipped` with why. UsageError when none can be compared.
EstimateChecks check_estimates(const std::vector<std::filesystem::path>& directories, const CostTable& table);

}  // namespace skipframe
