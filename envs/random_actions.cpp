#include "envs/random_actions.h"

namespace skipframe {

std::vector<double> uniform_random_action(const EnvSpec& spec, RandomState& random) {
  std::vector<double> action(spec.action_dim);
  for (int i = 0; i < spec.action_dim; ++i) action[i] = random.uniform(spec.action_low[i], spec.action_high[i]);
  return action;
}

}  // namespace skipframe
