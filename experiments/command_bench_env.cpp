// `skipframe bench env --task T --frames N --json`: physics, rendering and agent-step throughput of
// one task, for each render setting (default, then fast).
#include <fmt/format.h>

#include <cstdlib>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/machine_load.h"
#include "core/stopwatch.h"
#include "envs/action_repeat.h"
#include "envs/dmc_env.h"
#include "envs/random_actions.h"
#include "experiments/commands.h"

namespace skipframe {
namespace {

struct BenchEnvArgs {
  std::string task;
  int frames = 300;
  int size = 100;
  bool json = false;
  std::string out;
};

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

nlohmann::ordered_json bench_quality(const BenchEnvArgs& args, RenderQuality quality) {
  EnvOptions options;
  options.observation_kind = ObservationKind::Pixels;
  options.image_height = options.image_width = args.size;
  options.render_quality = quality;
  const auto env = make_env(args.task, options);
  const EnvSpec& spec = env->spec();
  RandomState random(0);
  env->reset(0);
  env->render();  // warm-up: the first frame compiles llvmpipe's shaders

  // Physics alone: many more steps than frames, since a step costs microseconds.
  const int physics_control_steps = std::max(args.frames * 20, 2000);
  const double physics_seconds = time_steps(*env, random, physics_control_steps, false);

  // Rendering alone: step without rendering, then time only the render of each new state.
  std::vector<std::uint8_t> frame(spec.frame_bytes());
  double render_seconds = 0.0;
  TimeStep time_step = env->reset();
  for (int i = 0; i < args.frames; ++i) {
    if (time_step.last()) time_step = env->reset();
    time_step = env->step(uniform_random_action(spec, random), false);
    Stopwatch watch;
    env->render_into(frame.data());
    render_seconds += watch.seconds();
  }

  // Agent steps at the task's default action repeat with every skipped frame rendered, as the
  // skipped-frame buffers need.
  ActionRepeat repeat(*env, spec.default_action_repeat);
  const int agent_steps = std::max(1, args.frames / spec.default_action_repeat);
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
  result["render_frames_per_s"] = args.frames / render_seconds;
  result["agent_steps_per_s"] = agent_steps / agent_seconds;
  result["action_repeat"] = spec.default_action_repeat;
  return result;
}

void run_bench_env(const BenchEnvArgs& args) {
  if (args.frames < 1 || args.frames > 1000000) usage_error("--frames {} is out of range: it must be in 1..1000000", args.frames);
  nlohmann::ordered_json report;
  report["benchmark"] = "env";
  report["task"] = args.task;
  report["frames"] = args.frames;
  report["render_size"] = args.size;
  report["hardware_threads"] = std::thread::hardware_concurrency();
  report["load_average_1m"] = load_average_1min();
  report["default"] = bench_quality(args, RenderQuality::Default);
  report["fast"] = bench_quality(args, RenderQuality::Fast);
  if (!args.out.empty()) write_file_atomically(args.out, report.dump(2) + "\n");
  if (args.json) {
    fmt::print("{}\n", report.dump());
    return;
  }
  fmt::print("{} at {}x{}, {} frames\n", args.task, args.size, args.size, args.frames);
  for (const char* quality : {"default", "fast"}) {
    const auto& r = report[quality];
    fmt::print("  {:<8} physics {:>9.0f} steps/s   render {:>7.1f} frames/s   agent {:>7.1f} steps/s (K={})\n", quality,
               r["physics_steps_per_s"].get<double>(), r["render_frames_per_s"].get<double>(),
               r["agent_steps_per_s"].get<double>(), r["action_repeat"].get<int>());
  }
}

}  // namespace

void add_bench_env_command(CLI::App& bench) {
  CLI::App* command = bench.add_subcommand("env", "Physics, render and agent-step throughput of a task");
  auto args = std::make_shared<BenchEnvArgs>();
  command->add_option("--task", args->task, "Task name (see `skipframe tasks`)")->required();
  command->add_option("--frames", args->frames, "Frames to render per setting")->capture_default_str();
  command->add_option("--render-size", args->size, "Frame height and width")->capture_default_str()
      ->check(CLI::Range(1, 4096));
  command->add_flag("--json", args->json, "Print one JSON object");
  command->add_option("--out", args->out, "Also write the JSON to this file");
  command->callback([args] { run_bench_env(*args); });
}

}  // namespace skipframe
