#pragma once
// The Env seam: what every environment gives the rest of skipframe.
//
// An Env is a dm_env-style episodic environment. reset(seed) reseeds its generator and starts an
// episode; reset() starts the next episode from the same generator (as dm_control does when one
// environment instance runs many episodes). step() applies one control step.
#include <cstdint>
#include <string>
#include <vector>

namespace skipframe {

enum class ObservationKind { States, Pixels };

const char* to_string(ObservationKind kind);
ObservationKind parse_observation_kind(const std::string& text);  // "states" | "pixels"

struct EnvSpec {
  std::string task;
  ObservationKind observation_kind = ObservationKind::States;
  int state_dim = 0;                 // length of the float64 state vector (dm_control's order)
  int image_height = 0;              // pixel frames are uint8 [3, image_height, image_width]
  int image_width = 0;
  int action_dim = 0;
  std::vector<double> action_low;    // per dimension
  std::vector<double> action_high;
  double physics_timestep = 0.0;     // seconds per physics step
  int n_sub_steps = 1;               // physics steps per control step
  double control_timestep = 0.0;     // physics_timestep * n_sub_steps
  int episode_steps = 1000;          // control steps per episode (no early termination)
  int default_action_repeat = 1;     // the paper's K for this task
  std::string camera;                // camera the pixels come from
  // TimeStep::physics: [time, qpos, qvel, act, qacc_warmstart] (Physics::flat_state), then the
  // model values the episode set (Task::episode_model: reacher-easy's target).
  int physics_state_dim = 0;
  // Of those, the episode's model values (last), and whether they enter the dynamics: finger-spin's
  // damping does; reacher-easy's target, with contacts off, only rewards and draws.
  int episode_model_dim = 0;
  bool episode_model_in_dynamics = false;
  int physics_qpos_dim = 0;          // nq: qpos starts at index 1
  int physics_qvel_dim = 0;          // nv: qvel follows qpos

  // states: {state_dim}; pixels: {3, image_height, image_width}.
  std::vector<int> observation_shape() const;
  std::size_t frame_bytes() const { return 3u * image_height * image_width; }
};

enum class StepType { First, Mid, Last };

struct TimeStep {
  StepType type = StepType::First;
  double reward = 0.0;    // reward of the step that led here; 0 on First
  double discount = 1.0;  // always 1: DMC episodes end by time limit only
  std::vector<double> state;         // always filled, also in pixel mode
  std::vector<double> physics;       // the simulator state after the step (EnvSpec::physics_state_dim
                                     // values): what a pseudo-action probe restores
  std::vector<std::uint8_t> pixels;  // pixel mode: uint8 CHW (3 x H x W, row 0 at the top),
                                     // empty when the step was not rendered
  bool first() const { return type == StepType::First; }
  bool last() const { return type == StepType::Last; }
};

class Env {
 public:
  virtual ~Env() = default;
  virtual const EnvSpec& spec() const = 0;
  virtual TimeStep reset(std::uint32_t seed) = 0;
  // Reseeds the generator without starting an episode (reset(seed) is seed(seed) then reset()).
  virtual void seed(std::uint32_t seed) = 0;
  virtual TimeStep reset() = 0;
  // render=false skips the (expensive) frame; the TimeStep then has empty pixels.
  virtual TimeStep step(const std::vector<double>& action, bool render = true) = 0;
  // Renders the current state (pixel mode); used when a skipped render is needed after all.
  virtual std::vector<std::uint8_t> render() = 0;

  // The episode-start generator as text, and back: a checkpoint inside an episode keeps the state
  // from before the episode's reset and replays the episode's actions (core/trainer/checkpoint.h).
  virtual std::string generator_state() const = 0;
  virtual void set_generator_state(const std::string& state) = 0;
};

}  // namespace skipframe
