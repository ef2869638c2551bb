#pragma once
// A sweep's estimates scaled to the machine it runs on, by the runs of the same preset that
// finished there in the same output folder (all of them, whatever --only selects).
//
// The cost table (cost_model.h) is measured on one machine; on another its estimates are off by
// 2-3x (docs/benchmarks.md, "A slower machine"). A finished run's summary.json records its wall
// time, threads and machine, so the preset's finished runs measure the table's error where the
// sweep runs:
//   ratio = sum(wall_s x threads) / sum(estimated_s x table threads)
// over the finished runs whose machine equals this one, and every run still to go gets
// cost x ratio. The ratio is taken over the finished runs of the same obs and method when there
// are any (pixels renders every skipped frame for some methods and not for others, so methods
// miss by different factors), else over those of the same obs; else the run keeps the table's
// estimate. Wall time counts what really happened (other jobs beside the run, pauses), which is
// what the estimate of a sweep on the same machine should count too.
#include <map>
#include <string>
#include <vector>

#include "experiments/sweep/sweep_plan.h"

namespace skipframe {

struct CalibrationRatio {
  double measured_s = 0.0;   // the finished runs' wall_s x threads
  double estimated_s = 0.0;  // their full estimates x the table's threads
  int runs = 0;
  double ratio() const { return measured_s / estimated_s; }
};

struct CostCalibration {
  std::string machine;
  std::map<std::string, CalibrationRatio> by_obs;         // "pixels", "states"
  std::map<std::string, CalibrationRatio> by_obs_method;  // "pixels/sac_idm", ...
  int runs = 0;  // finished runs it was measured on
  // The ratio for a run of `obs` and `method`: by_obs_method's, else by_obs's; nullptr when neither has one.
  const CalibrationRatio* ratio_for(const std::string& obs, const std::string& method) const;
};

// From the finished runs of `sweep` whose summary (SweepRun::summary, read by plan_sweep) names
// `machine` (describe_machine() of the caller) and its threads, and that have an estimate. A
// summary.json that could not be read counts as no measurement, not as an error: the estimates
// only advise.
CostCalibration calibrate_costs(const std::vector<SweepRun>& sweep, const std::string& machine, int table_threads);

// Scales the time of every unfinished run's estimates (plan.cost and cost_to_go) by its ratio;
// memory is left as estimated. Returns the number of runs it scaled.
int apply_calibration(std::vector<SweepRun>& sweep, const CostCalibration& calibration);

// One line for the sweep's header: what the estimates were scaled by and from how many runs, or
// that no run of the sweep has finished on this machine yet.
std::string calibration_text(const CostCalibration& calibration);

}  // namespace skipframe
