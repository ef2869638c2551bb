#include "experiments/bench/env_benchmark.h"

#include <algorithm>
#include <vector>

#include "core/util/random_state.h"
#include "core/util/stopwatch.h"
#include "envs/action_repeat.h"
#include "envs/dmc_env.h"
#include "envs/random_actions.h"

namespace skipframe {
namespace {

// Control steps with a random policy, resetting at episode ends; returns seconds spent stepping.
double time_steps(DmcEnv& env, RandomState& random, int steps, bool render) {
  double seconds = 0.0;
  TimeStep time_step = env.reset();
  for (int i = 0; i < steps; ++i) {
    if (time_step.last()) time_step = env.reset();
    const std::vector<double> action = uniform_random_action(env.spec(), random);
    Stopwatch watch;
    time_step = env.step(action, render);
    seconds += watch.seconds();
  }
  return seconds;
}

}  // namespace

nlohmann::ordered_json measure_env_throughput(const std::string& task, int frames, int size, RenderQuality quality) {
  EnvOptions options;
  options.observation_kind = ObservationKind::Pixels;
  options.image_height = options.image_width = size;
  options.render_quality = quality;
  const auto env = make_env(task, options);
  const EnvSpec& spec = env->spec();
  RandomState random(0);
  env->reset(0);
  env->render();  // warm-up: the first frame compiles llvmpipe's shaders

  // Physics alone: many more steps than frames, since a step costs microseconds.
  const int physics_control_steps = std::max(frames * 20, 2000);
  const double physics_seconds = time_steps(*env, random, physics_control_steps, false);

  // Rendering alone: step without rendering, then time only the render of each new state.
  std::vector<std::uint8_t> frame(spec.frame_bytes());
  double render_seconds = 0.0;
  TimeStep time_step = env->reset();
  for (int i = 0; i < frames; ++i) {
    if (time_step.last()) time_step = env->reset();
    time_step = env->step(uniform_random_action(spec, random), false);
    Stopwatch watch;
    env->render_into(frame.data());
    render_seconds += watch.seconds();
  }

  // Agent steps at the task's default action repeat with every skipped frame rendered, as the
  // skipped-frame buffers need.
  ActionRepeat repeat(*env, spec.default_action_repeat);
  const int agent_steps = std::max(1, frames / spec.default_action_repeat);
  repeat.reset(1);
  Stopwatch agent_watch;
  for (int i = 0; i < agent_steps; ++i) {
    const AgentStep step = repeat.step(uniform_random_action(spec, random), FrameRendering::All);
    if (step.last) repeat.reset();
  }
  const double agent_seconds = agent_watch.seconds();

  nlohmann::ordered_json result;
  result["render_quality"] = to_string(quality);
  result["physics_steps_per_s"] = physics_control_steps * spec.n_sub_steps / physics_seconds;
  result["control_steps_per_s"] = physics_control_steps / physics_seconds;
  result["render_frames_per_s"] = frames / render_seconds;
  result["agent_steps_per_s"] = agent_steps / agent_seconds;
  result["action_repeat"] = spec.default_action_repeat;
  return result;
}

}  // namespace skipframe
