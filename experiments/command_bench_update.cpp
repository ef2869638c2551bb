// `skipframe bench update --method M --obs pixels|states --batch 128 [--threads N] --json`: the
// cost of full agent steps (one update on a D1 batch plus M extra critic updates, with their
// sampling and relabeling) on a filled replay store, as the trainer runs them, broken down by
// phase; the rate of the pixel critic update in GFLOP/s next to the rate of one large convolution
// forward on the same threads (the practical ceiling).
//
// The store is filled with whole episodes: pixel runs cycle a few hundred real frames of the task
// (experiments/cycled_episode.h), state runs roll the task out with random actions. Any run
// setting can be changed with --set (e.g. --set agent.idm_update=joint --set train.extra_updates=2).
#include <fmt/format.h>

#include <time.h>

#include <algorithm>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "agents/adam_backend.h"
#include "agents/gemm_backend.h"
#include "agents/operator_profile.h"
#include "agents/sac_config.h"
#include "agents/settings_table.h"
#include "agents/torch_allocator.h"
#include "agents/torch_runtime.h"
#include "agents/update_cost.h"
#include "buffers/replay_store.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/machine_load.h"
#include "core/phase_profile.h"
#include "core/random_state.h"
#include "core/stopwatch.h"
#include "core/version.h"
#include "envs/action_repeat.h"
#include "envs/random_actions.h"
#include "experiments/commands.h"
#include "experiments/cycled_episode.h"
#include "experiments/training_run.h"

namespace skipframe {
namespace {

const std::vector<std::string> kPhases = {"critic", "actor", "idm_fit", "relabel", "extra_critic", "sample"};

// This process's CPU time: on a shared machine it is inflated far less than wall time by other
// processes (cache and memory-bandwidth contention remain).
double process_cpu_seconds() {
  timespec now{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

struct BenchUpdateArgs {
  std::string task = "cheetah-run";
  std::string method = "sac";
  std::string obs = "pixels";
  int batch = 128;
  int threads = 1;
  int steps = 0;     // timed agent steps; 0 = 6 for pixels, 200 for states
  int warmup = 2;    // untimed agent steps first (allocations, oneDNN primitives)
  int episodes = 2;  // episodes in the store
  int profile = 0;   // critic updates run under the operator profiler (0 = none)
  bool profile_shapes = false;  // list the profiled operators by input sizes too
  std::vector<std::string> overrides;
  bool json = false;
  std::string out;
};

// Fills `store` with `episodes` whole episodes of the run's task.
void fill_store(const TrainerSettings& settings, const EnvSpec& spec, int episodes, ReplayStore& store) {
  const auto env = make_env(settings.task, env_options_for(settings));
  if (spec.observation_kind == ObservationKind::Pixels) {
    const std::vector<std::vector<std::uint8_t>> frames = render_episode_frames(*env, 200, 1);
    TimeStep first;
    first.pixels = frames[0];
    for (int e = 0; e < episodes; ++e) {
      store.begin_episode(first);
      for (const AgentStep& step : build_episode(spec, settings.action_repeat, true, frames, 1 + e))
        store.add_agent_step(step);
    }
    return;
  }
  ActionRepeat repeat(*env, settings.action_repeat);
  RandomState random(1);
  for (int e = 0; e < episodes; ++e) {
    store.begin_episode(repeat.reset(static_cast<std::uint32_t>(1 + e)));
    AgentStep step;
    do {
      step = repeat.step(uniform_random_action(spec, random));
      store.add_agent_step(step);
    } while (!step.last);
  }
}

nlohmann::ordered_json run_bench(const BenchUpdateArgs& args) {
  if (args.batch < 1) usage_error("--batch {} is out of range: it must be >= 1", args.batch);
  if (args.steps < 0) usage_error("--steps {} is out of range: it must be >= 1 (0 = the default)", args.steps);
  if (args.episodes < 1) usage_error("--episodes {} is out of range: it must be >= 1", args.episodes);
  if (args.profile < 0) usage_error("--profile {} is out of range: it must be >= 0", args.profile);
  Config config;
  config.set_string("run.task", args.task);
  config.set_string("run.method", args.method);
  config.set_string("run.obs", args.obs);
  config.set_int("run.threads", args.threads);
  config.set_int("train.batch_size", args.batch);
  config.set_int("train.seed_agent_steps", args.batch);  // only checked against the batch here
  for (const std::string& assignment : args.overrides) config.set_from_text(assignment);
  const PreparedRun run = prepare_run(config);
  const TrainerSettings& s = run.settings;
  apply_torch_runtime({s.device, s.threads});

  const auto env = make_env(s.task, env_options_for(s));
  const EnvSpec& spec = env->spec();
  Method method = build_method(run, spec);
  const bool uses_skipped = method.relabeler->uses_skipped_frames();

  ReplayOptions replay = replay_options_for(spec, s.action_repeat);
  replay.frame_stack = s.frame_stack;
  replay.d1_capacity = s.d1_capacity;
  replay.d2_capacity = s.d2_capacity;
  replay.store_skipped_frames = true;  // the same store for every method: only the updates differ
  replay.compression =
      spec.observation_kind == ObservationKind::Pixels ? parse_frame_compression(s.compression) : FrameCompression::None;
  ReplayStore store(replay);
  fill_store(s, spec, args.episodes, store);
  if (store.d1_size() < s.batch_size) {
    usage_error("bench update: the store holds {} D1 transitions, fewer than --batch {} (raise --episodes)",
                store.d1_size(), s.batch_size);
  }

  std::mt19937_64 sampler(static_cast<std::uint64_t>(s.seed) + 2);
  TransitionBatch d1_batch, d2_batch, extra_batch;
  std::int64_t update_index = 0;
  // One agent step after the seed phase, as OffPolicyTrainer runs it.
  auto agent_step = [&] {
    {
      const ScopedPhase phase("sample");
      store.sample_d1(s.batch_size, sampler, d1_batch);
    }
    {
      const ScopedPhase phase("critic");  // what update() does outside its marked idm_fit and actor
      method.agent->update(d1_batch, update_index++);
    }
    for (int m = 0; m < s.extra_updates; ++m) {
      if (uses_skipped) {
        {
          const ScopedPhase phase("sample");
          store.sample_d2(s.batch_size, sampler, d2_batch);
        }
        const ScopedPhase phase("extra_critic");  // less its marked relabel
        method.relabeler->update_critic_on_skipped(d2_batch, *method.agent);
      } else {
        {
          const ScopedPhase phase("sample");
          store.sample_d1(s.batch_size, sampler, extra_batch);
        }
        const ScopedPhase phase("extra_critic");
        method.agent->update_critic(extra_batch);
      }
    }
  };

  const bool pixels = spec.observation_kind == ObservationKind::Pixels;
  const int steps = args.steps > 0 ? args.steps : (pixels ? 6 : 200);
  for (int i = 0; i < args.warmup; ++i) agent_step();
  PhaseProfile profile;
  Stopwatch watch;
  const double cpu_start = process_cpu_seconds();
  {
    const ActivePhaseProfile active(profile);
    for (int i = 0; i < steps; ++i) agent_step();
  }
  const double step_ms = watch.seconds() * 1e3 / steps;
  const double step_cpu_ms = (process_cpu_seconds() - cpu_start) * 1e3 / steps;

  // The critic update alone (a D1 critic-only update, augmentation included), for its rate.
  const int critic_repeats = pixels ? 4 : 100;
  store.sample_d1(s.batch_size, sampler, extra_batch);
  method.agent->update_critic(extra_batch);
  Stopwatch critic_watch;
  for (int i = 0; i < critic_repeats; ++i) method.agent->update_critic(extra_batch);
  const double critic_ms = critic_watch.seconds() * 1e3 / critic_repeats;

  // The same critic update, operator by operator (the profiler adds a few microseconds a call).
  nlohmann::ordered_json operator_table = nlohmann::ordered_json::array();
  if (args.profile > 0) {
    Stopwatch profile_watch;
    const std::vector<OperatorTime> operators = profile_operators([&] {
      for (int i = 0; i < args.profile; ++i) method.agent->update_critic(extra_batch);
    }, args.profile_shapes);
    const double profiled_ms = profile_watch.seconds() * 1e3 / args.profile;
    for (const OperatorTime& op : operators) {
      const double self_ms = op.self_ms / args.profile;
      if (self_ms < 0.05) continue;  // the long tail of bookkeeping operators
      nlohmann::ordered_json row;
      row["operator"] = op.name;
      if (args.profile_shapes) row["input_shapes"] = op.input_shapes;
      row["calls_per_update"] = static_cast<double>(op.calls) / args.profile;
      row["self_ms_per_update"] = self_ms;
      row["share_of_update"] = self_ms / profiled_ms;
      operator_table.push_back(row);
    }
  }

  nlohmann::ordered_json report;
  report["benchmark"] = "update";
  report["task"] = s.task;
  report["method"] = s.method;
  report["obs"] = s.obs;
  report["batch"] = s.batch_size;
  report["threads"] = torch_thread_count();
  report["torch_allocator"] = torch_cpu_allocator_name();
  report["linear_gemm"] = gemm_backend_name();
  report["adam"] = adam_backend_name();
  report["action_repeat"] = s.action_repeat;
  report["extra_updates"] = s.extra_updates;
  report["agent_steps_timed"] = steps;
  report["ms_per_agent_step"] = step_ms;
  report["cpu_ms_per_agent_step"] = step_cpu_ms;  // all threads' CPU time
  nlohmann::ordered_json breakdown;
  double accounted = 0.0;
  for (const std::string& phase : kPhases) {
    breakdown[phase] = profile.seconds(phase) * 1e3 / steps;
    accounted += profile.seconds(phase);
  }
  breakdown["other"] = std::max(0.0, step_ms - accounted * 1e3 / steps);
  report["breakdown_ms"] = breakdown;
  report["critic_update_ms"] = critic_ms;
  if (args.profile > 0) report["critic_update_operators"] = operator_table;

  const std::string agent_name = method_spec_for(s).agent;
  if (agent_name == "sac") {
    const SacConfig sac = sac_settings().from_map(section_settings(run.config, "agent"));
    const AgentContext context = agent_context_for(s, spec);
    const double flops = critic_update_flops(context, sac, s.batch_size);
    report["idm_update"] = sac.idm_update;
    report["critic_update_gflop"] = flops / 1e9;
    report["critic_gflops"] = flops / (critic_ms * 1e-3) / 1e9;
    if (pixels) {
      const double critic_rate = report["critic_gflops"].get<double>();
      const double conv_rate = measure_large_conv_gflops(sac, s.batch_size);
      const double mix_rate = measure_conv_mix_gflops(context, sac, s.batch_size);
      report["conv_gflops"] = conv_rate;
      report["critic_fraction_of_conv"] = critic_rate / conv_rate;
      report["conv_mix_gflops"] = mix_rate;  // the update's own convolutions, kernel by kernel
      report["critic_fraction_of_conv_mix"] = critic_rate / mix_rate;
    } else {
      report["conv_gflops"] = nullptr;  // no convolutions in a state encoder
    }
  }
  report["hardware_threads"] = std::thread::hardware_concurrency();
  report["load_average_1m"] = load_average_1min();
  report["commit"] = git_commit();
  return report;
}

void print_text(const nlohmann::ordered_json& r) {
  fmt::print("{} {} {} batch {} threads {}: {:.1f} ms per agent step (M = {})\n", r["task"].get<std::string>(),
             r["method"].get<std::string>(), r["obs"].get<std::string>(), r["batch"].get<int>(),
             r["threads"].get<int>(), r["ms_per_agent_step"].get<double>(), r["extra_updates"].get<int>());
  for (const auto& [phase, ms] : r["breakdown_ms"].items()) fmt::print("  {:<13} {:>9.2f} ms\n", phase, ms.get<double>());
  fmt::print("  critic update {:.1f} ms", r["critic_update_ms"].get<double>());
  if (r.contains("critic_gflops")) fmt::print(", {:.1f} GFLOP/s", r["critic_gflops"].get<double>());
  if (r.contains("conv_gflops") && !r["conv_gflops"].is_null())
    fmt::print(" against a conv forward's {:.1f} GFLOP/s ({:.0f}%) and its conv mix's {:.1f} GFLOP/s ({:.0f}%)",
               r["conv_gflops"].get<double>(), 100.0 * r["critic_fraction_of_conv"].get<double>(),
               r["conv_mix_gflops"].get<double>(), 100.0 * r["critic_fraction_of_conv_mix"].get<double>());
  fmt::print("\n");
  if (r.contains("critic_update_operators")) {
    fmt::print("  critic update by operator (self time per update):\n");
    for (const auto& row : r["critic_update_operators"]) {
      fmt::print("    {:<44} {:>6.1f} calls {:>8.2f} ms {:>5.1f}%{}\n", row["operator"].get<std::string>(),
                 row["calls_per_update"].get<double>(), row["self_ms_per_update"].get<double>(),
                 100.0 * row["share_of_update"].get<double>(),
                 row.contains("input_shapes") ? "  " + row["input_shapes"].get<std::string>() : std::string());
    }
  }
}

}  // namespace

void add_bench_update_command(CLI::App& bench) {
  CLI::App* command = bench.add_subcommand("update", "Cost of full agent steps on a filled buffer, by phase");
  auto args = std::make_shared<BenchUpdateArgs>();
  command->add_option("--task", args->task, "Task whose frames, action size and K are used")->capture_default_str();
  command->add_option("--method", args->method, "sac, sac_avg, sac_idm, sac_idm_aux, rad, rad_avg, rad_idm")
      ->capture_default_str();
  command->add_option("--obs", args->obs, "pixels or states")->check(CLI::IsMember({"pixels", "states"}))
      ->capture_default_str();
  command->add_option("--batch", args->batch, "Batch size, from each buffer")->capture_default_str();
  command->add_option("--threads", args->threads, "LibTorch intra-op threads")->check(CLI::Range(1, 256))
      ->capture_default_str();
  command->add_option("--steps", args->steps, "Timed agent steps (0: 6 for pixels, 200 for states)")
      ->capture_default_str();
  command->add_option("--warmup", args->warmup, "Untimed agent steps first")->check(CLI::Range(0, 1000))
      ->capture_default_str();
  command->add_option("--episodes", args->episodes, "Episodes in the store")->capture_default_str();
  command->add_option("--profile", args->profile,
                      "Also run this many critic updates under LibTorch's profiler and list their operators")
      ->capture_default_str();
  command->add_flag("--profile-shapes", args->profile_shapes, "With --profile: list operators by input sizes too");
  command->add_option("--set", args->overrides, "Override any run setting: key=value (repeatable)");
  command->add_flag("--json", args->json, "Print one JSON object");
  command->add_option("--out", args->out, "Also write the JSON to this file");
  command->callback([args] {
    const nlohmann::ordered_json report = run_bench(*args);
    if (!args->out.empty()) write_file_atomically(args->out, report.dump(2) + "\n");
    if (args->json) fmt::print("{}\n", report.dump());
    else print_text(report);
  });
}

}  // namespace skipframe
