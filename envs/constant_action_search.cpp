#include "envs/constant_action_search.h"

namespace skipframe {

void replay_window(PhysicsReplay& env, const std::vector<double>& start, const std::vector<std::vector<double>>& sequence,
                   std::vector<double>& reached, double* reward_sum) {
  env.restore_physics(start);
  for (const std::vector<double>& action : sequence) {
    env.step_physics(action);
    if (reward_sum != nullptr) *reward_sum += env.physics_reward();
  }
  env.physics_state(reached);
}

SquaredWindowError squared_window_error(const std::vector<double>& reached, const double* target, const double* scale,
                                        int qpos_dim, int qvel_dim) {
  constexpr int kFirst = 1;  // qpos follows the time at index 0
  SquaredWindowError error;
  for (int d = 0; d < qpos_dim + qvel_dim; ++d) {
    const double normalised = (reached[kFirst + d] - target[d]) / scale[d];
    (d < qpos_dim ? error.position : error.velocity) += normalised * normalised;
    error.total += normalised * normalised;
  }
  return error;
}

std::vector<double> best_constant_action(PhysicsReplay& env, const std::vector<double>& start, const double* target,
                                         const double* scale, int steps, const std::vector<double>& initial) {
  constexpr double kInverseGolden = 0.6180339887498949;
  const EnvSpec& spec = env.spec();
  std::vector<double> reached;
  const auto cost = [&](const std::vector<double>& action) {
    replay_window(env, start, std::vector<std::vector<double>>(steps, action), reached);
    return squared_window_error(reached, target, scale, spec.physics_qpos_dim, spec.physics_qvel_dim).total;
  };
  std::vector<double> best = initial;
  double best_cost = cost(best);
  std::vector<double> trial = best;
  const auto cost_at = [&](std::size_t d, double value) {
    trial = best;
    trial[d] = value;
    const double c = cost(trial);
    if (c < best_cost) {
      best_cost = c;
      best = trial;
    }
    return c;
  };
  for (int sweep = 0; sweep < kConstantActionSearchSweeps; ++sweep) {
    for (std::size_t d = 0; d < best.size(); ++d) {
      double lo = spec.action_low[d], hi = spec.action_high[d];
      double x1 = hi - kInverseGolden * (hi - lo), x2 = lo + kInverseGolden * (hi - lo);
      double f1 = cost_at(d, x1), f2 = cost_at(d, x2);
      for (int step = 0; step < kConstantActionSearchSteps; ++step) {
        if (f1 < f2) {
          hi = x2;
          x2 = x1;
          f2 = f1;
          x1 = hi - kInverseGolden * (hi - lo);
          f1 = cost_at(d, x1);
        } else {
          lo = x1;
          x1 = x2;
          f1 = f2;
          x2 = lo + kInverseGolden * (hi - lo);
          f2 = cost_at(d, x2);
        }
      }
    }
  }
  return best;
}

}  // namespace skipframe
