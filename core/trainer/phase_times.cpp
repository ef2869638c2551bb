#include "core/trainer/phase_times.h"

#include <algorithm>

namespace skipframe {
namespace {

constexpr const char* kPhaseNames[] = {"act", "env", "store", "label", "update", "idm_pretrain", "probe", "eval",
                                       "checkpoint"};
static_assert(sizeof(kPhaseNames) / sizeof(kPhaseNames[0]) == PhaseTimes::kPhases, "one name per TrainPhase");

}  // namespace

double PhaseTimes::total() const {
  double sum = 0.0;
  for (const double s : seconds_) sum += s;
  return sum;
}

std::vector<std::string> PhaseTimes::columns() {
  std::vector<std::string> names = {"env_step"};
  for (const char* phase : kPhaseNames) names.push_back(std::string(phase) + "_s");
  names.push_back("other_s");
  return names;
}

std::vector<double> PhaseTimes::row(double env_step, double interval_s) const {
  std::vector<double> values = {env_step};
  values.insert(values.end(), seconds_.begin(), seconds_.end());
  values.push_back(std::max(0.0, interval_s - total()));
  return values;
}

}  // namespace skipframe
