#include "envs/dmc_env.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/util/errors.h"
#include "envs/task_registry.h"

namespace skipframe {

DmcEnv::DmcEnv(std::unique_ptr<Task> task, const EnvOptions& options)
    : task_(std::move(task)), physics_(task_->info().model_file), options_(options) {
  const TaskInfo& info = task_->info();
  const mjModel* m = physics_.model();
  spec_.task = info.name;
  spec_.observation_kind = options.observation_kind;
  spec_.physics_timestep = m->opt.timestep;
  // rl/control.py: n_sub_steps = round(control_timestep / timestep), 1 when none is given.
  spec_.n_sub_steps =
      info.control_timestep > 0 ? static_cast<int>(std::lround(info.control_timestep / m->opt.timestep)) : 1;
  spec_.control_timestep = spec_.physics_timestep * spec_.n_sub_steps;
  spec_.episode_steps = info.episode_steps;
  spec_.default_action_repeat = info.default_action_repeat;
  spec_.camera = options.camera.empty() ? info.camera : options.camera;
  camera_id_ = physics_.id(mjOBJ_CAMERA, spec_.camera);
  task_->action_bounds(physics_, spec_.action_low, spec_.action_high);
  spec_.action_dim = static_cast<int>(spec_.action_low.size());
  std::vector<double> probe;
  task_->observation(physics_, probe);
  spec_.state_dim = static_cast<int>(probe.size());
  std::vector<double> episode_model;
  task_->episode_model(physics_, episode_model);
  spec_.physics_state_dim = physics_.flat_state_size() + static_cast<int>(episode_model.size());
  spec_.episode_model_dim = static_cast<int>(episode_model.size());
  spec_.episode_model_in_dynamics = !episode_model.empty() && task_->episode_model_in_dynamics();
  spec_.physics_qpos_dim = m->nq;
  spec_.physics_qvel_dim = m->nv;
  if (options.observation_kind == ObservationKind::Pixels) {
    if (options.image_height < 1 || options.image_width < 1 || options.image_height > 4096 ||
        options.image_width > 4096) {
      usage_error("render size {}x{} is out of range: height and width must be in 1..4096",
                  options.image_height, options.image_width);
    }
    spec_.image_height = options.image_height;
    spec_.image_width = options.image_width;
  }
}

TimeStep DmcEnv::reset(std::uint32_t seed) {
  random_.seed(seed);
  return reset();
}

TimeStep DmcEnv::reset() {
  // rl/control.py Environment.reset: reset_context (mj_resetData + forward without actuation),
  // initialize_episode, after_reset (forward without actuation), then observe.
  physics_.reset();
  task_->initialize_episode(physics_, random_);
  physics_.forward_without_actuation();
  step_count_ = 0;
  episode_running_ = true;
  TimeStep time_step;
  time_step.type = StepType::First;
  observe(time_step, true);
  return time_step;
}

void DmcEnv::validate_action(const std::vector<double>& action) const {
  if (static_cast<int>(action.size()) != spec_.action_dim) {
    usage_error("{}: action has {} values, the task takes {}", spec_.task, action.size(), spec_.action_dim);
  }
  for (std::size_t i = 0; i < action.size(); ++i) {
    if (!std::isfinite(action[i])) {
      usage_error("{}: action[{}] = {} is not a finite number", spec_.task, i, action[i]);
    }
  }
}

TimeStep DmcEnv::step(const std::vector<double>& action, bool render) {
  if (!episode_running_) usage_error("{}: step() called before reset() or after the episode ended", spec_.task);
  validate_action(action);
  task_->apply_action(physics_, action);
  physics_.step(spec_.n_sub_steps);
  ++step_count_;
  TimeStep time_step;
  time_step.reward = task_->reward(physics_);
  time_step.discount = 1.0;
  time_step.type = step_count_ >= spec_.episode_steps ? StepType::Last : StepType::Mid;
  if (time_step.last()) episode_running_ = false;
  observe(time_step, render);
  return time_step;
}

void DmcEnv::observe(TimeStep& time_step, bool render) {
  time_step.state.clear();
  time_step.state.reserve(spec_.state_dim);
  task_->observation(physics_, time_step.state);
  physics_state(time_step.physics);
  if (render && spec_.observation_kind == ObservationKind::Pixels) {
    time_step.pixels.resize(spec_.frame_bytes());
    render_into(time_step.pixels.data());
  }
}

void DmcEnv::render_into(std::uint8_t* chw_out) {
  if (!renderer_) {
    const int height = spec_.image_height > 0 ? spec_.image_height : options_.image_height;
    const int width = spec_.image_width > 0 ? spec_.image_width : options_.image_width;
    renderer_ = std::make_unique<OsmesaRenderer>(physics_.model(), width, height, options_.render_quality);
  }
  renderer_->render(physics_.model(), physics_.data(), camera_id_, chw_out);
}

std::vector<std::uint8_t> DmcEnv::render() {
  const int height = spec_.image_height > 0 ? spec_.image_height : options_.image_height;
  const int width = spec_.image_width > 0 ? spec_.image_width : options_.image_width;
  std::vector<std::uint8_t> frame(3u * height * width);
  render_into(frame.data());
  return frame;
}

void DmcEnv::restore_physics(const std::vector<double>& flat) {
  if (static_cast<int>(flat.size()) != spec_.physics_state_dim) {
    usage_error("{}: a physics state of {} values; this task's has {}", spec_.task, flat.size(),
                spec_.physics_state_dim);
  }
  // The model first: set_flat_state recomputes positions (the target's among them) from it.
  task_->set_episode_model(physics_, flat.data() + physics_.flat_state_size());
  physics_.set_flat_state(flat.data());
  episode_running_ = false;  // the episode's step count no longer describes this state
}

void DmcEnv::physics_state(std::vector<double>& out) const {
  physics_.flat_state(out);
  task_->episode_model(physics_, out);
}

void DmcEnv::physics_observation(std::vector<double>& out) const {
  out.clear();
  task_->observation(physics_, out);
}

bool DmcEnv::complete_physics_state(std::vector<double>& state, const std::vector<double>& observation) {
  if (static_cast<int>(state.size()) != physics_.flat_state_size()) {
    usage_error("{}: a stored state of {} values to complete; the simulator state has {}", spec_.task, state.size(),
                physics_.flat_state_size());
  }
  physics_.set_flat_state(state.data());  // positions from this state, with this env's model values
  episode_running_ = false;
  std::vector<double> values;
  const bool revealed = !observation.empty() && task_->episode_model_from_observation(physics_, observation, values);
  if (!revealed) {
    values.clear();
    task_->episode_model(physics_, values);
  }
  state.insert(state.end(), values.begin(), values.end());
  return revealed;
}

void DmcEnv::step_physics(const std::vector<double>& action) {
  validate_action(action);
  task_->apply_action(physics_, action);
  physics_.step(spec_.n_sub_steps);
}

std::vector<std::string> DmcEnv::coordinate_names() const {
  const mjModel& model = *physics_.model();
  std::vector<std::string> names;
  names.reserve(static_cast<std::size_t>(model.nq + model.nv));
  for (const bool velocity : {false, true}) {
    const int total = velocity ? model.nv : model.nq;
    for (int j = 0; j < model.njnt; ++j) {
      const int begin = velocity ? model.jnt_dofadr[j] : model.jnt_qposadr[j];
      int end = total;
      for (int other = 0; other < model.njnt; ++other) {
        const int address = velocity ? model.jnt_dofadr[other] : model.jnt_qposadr[other];
        if (address > begin) end = std::min(end, address);
      }
      const char* joint = mj_id2name(&model, mjOBJ_JOINT, j);
      const std::string name = fmt::format("{} {}", velocity ? "qvel" : "qpos", joint ? joint : fmt::format("joint{}", j));
      for (int i = begin; i < end; ++i) names.push_back(end - begin > 1 ? fmt::format("{}[{}]", name, i - begin) : name);
    }
  }
  return names;
}

std::unique_ptr<DmcEnv> make_env(const std::string& task_name, const EnvOptions& options) {
  return std::make_unique<DmcEnv>(make_task(task_name), options);
}

}  // namespace skipframe
