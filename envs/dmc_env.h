#pragma once
// DmcEnv: a Task on its own Physics, stepped and reset with dm_control's exact sequences
// (rl/control.py Environment), with an optional OSMesa renderer for pixel observations.
#include <memory>
#include <optional>

#include "envs/env.h"
#include "envs/osmesa_renderer.h"
#include "envs/physics_replay.h"
#include "envs/physics.h"
#include "envs/task.h"

namespace skipframe {

struct EnvOptions {
  ObservationKind observation_kind = ObservationKind::States;
  int image_height = 100;  // rendered size; 100 so that crops give 84
  int image_width = 100;
  RenderQuality render_quality = RenderQuality::Default;
  std::string camera;      // empty: the task's camera
};

class DmcEnv : public Env, public PhysicsReplay {
 public:
  DmcEnv(std::unique_ptr<Task> task, const EnvOptions& options);

  const EnvSpec& spec() const override { return spec_; }
  TimeStep reset(std::uint32_t seed) override;
  void seed(std::uint32_t seed) override { random_.seed(seed); }
  TimeStep reset() override;
  TimeStep step(const std::vector<double>& action, bool render = true) override;
  std::vector<std::uint8_t> render() override;
  std::string generator_state() const override { return random_.serialize(); }
  void set_generator_state(const std::string& state) override { random_.deserialize(state); }

  Physics& physics() { return physics_; }
  const Task& task() const { return *task_; }
  RandomState& random() { return random_; }
  int steps_taken() const { return step_count_; }

  // Renders the current physics into out (3 x H x W). Works in state mode too (a renderer is then
  // created on first use), so the `render` command and pixel probes can use any env.
  void render_into(std::uint8_t* chw_out) override;

  // ---- PhysicsReplay: stepping the env itself (step()) afterwards needs a reset() first ----
  void restore_physics(const std::vector<double>& flat) override;
  void step_physics(const std::vector<double>& action) override;
  double physics_reward() const override { return task_->reward(physics_); }
  void physics_state(std::vector<double>& out) const override;
  void physics_observation(std::vector<double>& out) const override;
  // Completes a simulator state an older binary stored without the episode's model values
  // (Physics::flat_state_size() values): with those `observation`, the state observation taken in
  // it, reveals (Task::episode_model_from_observation), else with this env's own. True when revealed.
  bool complete_physics_state(std::vector<double>& state, const std::vector<double>& observation);
  std::vector<std::string> coordinate_names() const override;

 private:
  void observe(TimeStep& time_step, bool render);
  void validate_action(const std::vector<double>& action) const;

  std::unique_ptr<Task> task_;
  Physics physics_;
  EnvOptions options_;
  EnvSpec spec_;
  int camera_id_ = 0;
  RandomState random_;
  std::unique_ptr<OsmesaRenderer> renderer_;
  int step_count_ = 0;
  bool episode_running_ = false;
};

// make_env("cheetah-run", options): the registry's task wrapped in a DmcEnv.
std::unique_ptr<DmcEnv> make_env(const std::string& task_name, const EnvOptions& options);

}  // namespace skipframe
