#pragma once
// The env-step rate behind a training run's "ETA". A run's seed phase (random actions, no
// updates) goes many times faster than the rest of it: from states, ~58 env steps/s against ~15
// once the agent learns. A rate averaged since the start would promise an end hours too early for
// most of the run, so once updates have started only the steps since then count.
#include <cstdint>

namespace skipframe {

class ProgressRate {
 public:
  // start_env_steps: where this process began (0, or the step of the checkpoint it resumed).
  explicit ProgressRate(std::int64_t start_env_steps) : start_steps_(start_env_steps), steps_(start_env_steps) {}

  // env_steps so far, seconds since this process began, and whether updates have started.
  void observe(std::int64_t env_steps, double seconds, bool learning);

  // Env steps per second: since updates started once a first interval of that phase has passed,
  // otherwise since the process began; 0 before any step.
  double steps_per_second() const;

  // Seconds until env step `target`; +infinity while no rate is known.
  double seconds_until(std::int64_t target) const;

 private:
  std::int64_t start_steps_;
  std::int64_t steps_;
  double seconds_ = 0.0;
  bool learning_ = false;
  std::int64_t learning_origin_steps_ = 0;
  double learning_origin_s_ = 0.0;
};

}  // namespace skipframe
