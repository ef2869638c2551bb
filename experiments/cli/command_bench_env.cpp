// `skipframe bench env --task T --frames N --json`: physics, rendering and agent-step throughput of
// one task, for each render setting (default, then fast).
#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <thread>

#include "core/util/atomic_file.h"
#include "core/util/errors.h"
#include "core/util/machine_load.h"
#include "experiments/cli/commands.h"
#include "experiments/bench/env_benchmark.h"

namespace skipframe {
namespace {

struct BenchEnvArgs {
  std::string task;
  int frames = 300;
  int size = 100;
  bool json = false;
  std::string out;
};

void run_bench_env(const BenchEnvArgs& args) {
  if (args.frames < 1 || args.frames > 1000000) usage_error("--frames {} is out of range: it must be in 1..1000000", args.frames);
  nlohmann::ordered_json report;
  report["benchmark"] = "env";
  report["task"] = args.task;
  report["frames"] = args.frames;
  report["render_size"] = args.size;
  report["hardware_threads"] = std::thread::hardware_concurrency();
  report["load_average_1m"] = load_average_1min();
  report["default"] = measure_env_throughput(args.task, args.frames, args.size, RenderQuality::Default);
  report["fast"] = measure_env_throughput(args.task, args.frames, args.size, RenderQuality::Fast);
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
