#pragma once
// PhysicsReplay: what replaying a stored window on the simulator needs, and nothing more: restore
// a stored simulator state (TimeStep::physics), apply one control step of an action with the
// task's own sequence, and read back the state, the reward, the observation and a frame. The
// pseudo-action probe and the oracle relabeler work through it; DmcEnv implements it.
#include <cstdint>
#include <string>
#include <vector>

#include "envs/env.h"

namespace skipframe {

class PhysicsReplay {
 public:
  virtual ~PhysicsReplay() = default;
  virtual const EnvSpec& spec() const = 0;
  // Sets the simulator to a TimeStep::physics vector (EnvSpec::physics_state_dim values).
  virtual void restore_physics(const std::vector<double>& flat) = 0;
  // One control step (apply the action, n_sub_steps physics steps), with no observation or
  // episode bookkeeping.
  virtual void step_physics(const std::vector<double>& action) = 0;
  // The task's reward for the state the simulator is in (what a step to it would have returned).
  virtual double physics_reward() const = 0;
  // The simulator state, as TimeStep::physics lays it out.
  virtual void physics_state(std::vector<double>& out) const = 0;
  // The task's state observation of the simulator state (TimeStep::state's values).
  virtual void physics_observation(std::vector<double>& out) const = 0;
  // The current state rendered as a 3 x H x W frame.
  virtual void render_into(std::uint8_t* chw_out) = 0;
  // "qpos <joint>" / "qvel <joint>" for each qpos and qvel coordinate, "[i]" for a joint's i-th.
  virtual std::vector<std::string> coordinate_names() const = 0;
};

}  // namespace skipframe
