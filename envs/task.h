#pragma once
// A Task is what dm_control calls a suite task: the model it runs on, how an episode starts, what
// the agent observes and how it is rewarded. DmcEnv turns a Task into an Env.
#include <memory>
#include <string>
#include <vector>

#include "core/util/random_state.h"
#include "envs/physics.h"

namespace skipframe {

struct TaskInfo {
  std::string name;               // e.g. "cheetah-run"
  std::string model_file;         // relative to envs/models
  double control_timestep = 0.0;  // seconds per control step; 0 = one physics step
  int episode_steps = 1000;
  int default_action_repeat = 4;  // the paper's K for this task
  std::string camera;             // camera name used for pixels
  std::string description;        // one line for `skipframe tasks`
};

class Task {
 public:
  virtual ~Task() = default;
  virtual const TaskInfo& info() const = 0;

  // Randomises the start of an episode, drawing from `random` in dm_control's order. Called after
  // Physics::reset(); DmcEnv runs forward_without_actuation() afterwards.
  virtual void initialize_episode(Physics& physics, RandomState& random) = 0;

  // Appends the state observation (dm_control's keys and order, flattened) to `out`.
  virtual void observation(const Physics& physics, std::vector<double>& out) const = 0;

  // Reward of the state the physics is in after a step.
  virtual double reward(const Physics& physics) const = 0;

  // Action bounds seen by the agent. Default: the actuators' ctrlrange.
  virtual void action_bounds(const Physics& physics, std::vector<double>& low, std::vector<double>& high) const;

  // Writes an agent action into ctrl. Default: copied unclipped, as dm_control does. Tasks whose
  // agent-facing range differs from ctrlrange (reach-duplo) rescale here.
  virtual void apply_action(Physics& physics, const std::vector<double>& action) const;

  // The model values initialize_episode sets (reacher-easy's target, finger-spin's damping), which
  // the simulator state does not hold. DmcEnv appends them to every TimeStep::physics and writes
  // them back on restore_physics, so a replayed window has the model its episode had: its rewards,
  // its frames and, where the values enter the dynamics, its steps. Always the same count; none by
  // default.
  virtual void episode_model(const Physics& physics, std::vector<double>& out) const;
  virtual void set_episode_model(Physics& physics, const double* values) const;
  // Whether those values change how the simulator steps. When they do not, a replay without them
  // still reaches the recorded states (only its rewards and frames differ). Default: they do.
  virtual bool episode_model_in_dynamics() const { return true; }
  // The episode_model values a state observation reveals, for `physics` set to the simulator state
  // it was taken in (with other model values): appended to `out`, or false where it reveals none.
  // It completes a state an older binary stored without them. Default: none.
  virtual bool episode_model_from_observation(const Physics& physics, const std::vector<double>& observation,
                                              std::vector<double>& out) const;
};

}  // namespace skipframe
