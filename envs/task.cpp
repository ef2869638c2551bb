#include "envs/task.h"

namespace skipframe {

void Task::action_bounds(const Physics& physics, std::vector<double>& low, std::vector<double>& high) const {
  const mjModel* m = physics.model();
  low.resize(m->nu);
  high.resize(m->nu);
  for (int i = 0; i < m->nu; ++i) {
    low[i] = m->actuator_ctrlrange[2 * i];
    high[i] = m->actuator_ctrlrange[2 * i + 1];
  }
}

void Task::apply_action(Physics& physics, const std::vector<double>& action) const {
  physics.set_control(action.data());
}

void Task::episode_model(const Physics&, std::vector<double>&) const {}

void Task::set_episode_model(Physics&, const double*) const {}

bool Task::episode_model_from_observation(const Physics&, const std::vector<double>&, std::vector<double>&) const {
  return false;
}

}  // namespace skipframe
