#include "experiments/sweep/cost_calibration.h"

#include <fmt/format.h>

#include <vector>


namespace skipframe {
namespace {

void scale_time(RunCost& cost, double factor) {
  for (double* part : {&cost.seed_s, &cost.idm_pretrain_s, &cost.train_env_s, &cost.update_s, &cost.eval_s}) {
    *part *= factor;
  }
}

}  // namespace

const CalibrationRatio* CostCalibration::ratio_for(const std::string& obs, const std::string& method) const {
  if (const auto exact = by_obs_method.find(obs + "/" + method); exact != by_obs_method.end()) return &exact->second;
  if (const auto any = by_obs.find(obs); any != by_obs.end()) return &any->second;
  return nullptr;
}

CostCalibration calibrate_costs(const std::vector<SweepRun>& sweep, const std::string& machine, int table_threads) {
  CostCalibration calibration;
  calibration.machine = machine;
  for (const SweepRun& run : sweep) {
    if (run.state != RunState::Finished || !run.plan.cost || run.plan.cost->total_s() <= 0.0) continue;
    const std::optional<RunSummary>& summary = run.summary;
    if (!summary || summary->machine != machine || summary->threads <= 0 || !(summary->wall_s > 0.0)) continue;
    const double measured = summary->wall_s * summary->threads;
    const double estimated = run.plan.cost->total_s() * table_threads;
    const TrainerSettings& settings = run.plan.prepared.settings;
    for (CalibrationRatio* ratio : {&calibration.by_obs[settings.obs],
                                    &calibration.by_obs_method[settings.obs + "/" + settings.method]}) {
      ratio->measured_s += measured;
      ratio->estimated_s += estimated;
      ++ratio->runs;
    }
    ++calibration.runs;
  }
  return calibration;
}

int apply_calibration(std::vector<SweepRun>& sweep, const CostCalibration& calibration) {
  int scaled = 0;
  for (SweepRun& run : sweep) {
    if (run.state == RunState::Finished) continue;
    const TrainerSettings& settings = run.plan.prepared.settings;
    const CalibrationRatio* ratio = calibration.ratio_for(settings.obs, settings.method);
    if (ratio == nullptr) continue;
    scale_time(run.cost_to_go, ratio->ratio());
    if (run.plan.cost) scale_time(*run.plan.cost, ratio->ratio());
    ++scaled;
  }
  return scaled;
}

std::string calibration_text(const CostCalibration& calibration) {
  if (calibration.runs == 0) {
    return "the cost table's estimates: no run of this preset in the output folder has finished on this machine yet";
  }
  std::vector<std::string> parts;
  for (const auto& [obs, ratio] : calibration.by_obs) {
    parts.push_back(fmt::format("{} x {:.2f} over {} run{}", obs, ratio.ratio(), ratio.runs, ratio.runs == 1 ? "" : "s"));
  }
  return fmt::format("the cost table's estimates scaled by the wall time of this preset's runs in the output "
                     "folder that finished on this machine ({}; by method where one has finished)",
                     fmt::join(parts, ", "));
}

}  // namespace skipframe
