#include "core/util/progress_rate.h"

#include <algorithm>
#include <limits>

namespace skipframe {

void ProgressRate::observe(std::int64_t env_steps, double seconds, bool learning) {
  if (learning && !learning_) {
    learning_ = true;
    learning_origin_steps_ = env_steps;
    learning_origin_s_ = seconds;
  }
  steps_ = env_steps;
  seconds_ = seconds;
}

double ProgressRate::steps_per_second() const {
  if (learning_ && steps_ > learning_origin_steps_ && seconds_ > learning_origin_s_) {
    return (steps_ - learning_origin_steps_) / (seconds_ - learning_origin_s_);
  }
  if (steps_ > start_steps_ && seconds_ > 0.0) return (steps_ - start_steps_) / seconds_;
  return 0.0;
}

double ProgressRate::seconds_until(std::int64_t target) const {
  const double rate = steps_per_second();
  if (rate <= 0.0) return std::numeric_limits<double>::infinity();
  return std::max<std::int64_t>(0, target - steps_) / rate;
}

}  // namespace skipframe
