#include "experiments/bench/update_benchmark.h"

#include "core/trainer/dmc_environments.h"

#include <time.h>

#include <algorithm>
#include <random>
#include <thread>

#include "agents/nn/adam_backend.h"
#include "agents/nn/gemm_backend.h"
#include "agents/nn/operator_profile.h"
#include "agents/sac/sac_config.h"
#include "core/util/settings_table.h"
#include "agents/nn/torch_allocator.h"
#include "agents/nn/torch_runtime.h"
#include "agents/sac/update_cost.h"
#include "buffers/replay_store.h"
#include "core/util/errors.h"
#include "core/util/machine_load.h"
#include "core/util/phase_profile.h"
#include "core/util/random_state.h"
#include "core/util/stopwatch.h"
#include "core/util/version.h"
#include "envs/action_repeat.h"
#include "envs/random_actions.h"
#include "experiments/bench/cycled_episode.h"
#include "experiments/run/training_run.h"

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

// Fills `store` with `episodes` whole episodes of the run's task, calling `after_step` after each
// agent step. Pixel stores get a few hundred real frames cycled (render speed would dominate)
// unless `simulated` asks for real rollouts: a store that keeps physics states needs them.
void fill_store(const TrainerSettings& settings, const EnvSpec& spec, int episodes, ReplayStore& store, bool simulated,
                const std::function<void()>& after_step) {
  const auto env = make_env(settings.task, env_options_for(settings));
  if (spec.observation_kind == ObservationKind::Pixels && !simulated) {
    const std::vector<std::vector<std::uint8_t>> frames = render_episode_frames(*env, 200, 1);
    TimeStep first;
    first.pixels = frames[0];
    for (int e = 0; e < episodes; ++e) {
      store.begin_episode(first);
      for (const AgentStep& step : build_episode(spec, settings.action_repeat, true, frames, 1 + e)) {
        store.add_agent_step(step);
        after_step();
      }
    }
    return;
  }
  ActionRepeat repeat(*env, settings.action_repeat);
  RandomState random(1);
  for (int e = 0; e < episodes; ++e) {
    store.begin_episode(repeat.reset(static_cast<std::uint32_t>(1 + e)));
    AgentStep step;
    do {
      std::vector<double> action = uniform_random_action(spec, random);
      for (double& value : action) value = static_cast<double>(static_cast<float>(value));  // as the trainer applies it
      step = repeat.step(action);
      store.add_agent_step(step);
      after_step();
    } while (!step.last);
  }
}

}  // namespace

nlohmann::ordered_json measure_agent_steps(const UpdateBenchmarkRequest& args) {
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
  const bool uses_skipped = method.relabeler->needs().skipped_frames;

  ReplayOptions replay = replay_options_for(spec, s.action_repeat);
  replay.frame_stack = s.frame_stack;
  replay.d1_capacity = s.d1_capacity;
  replay.d2_capacity = s.d2_capacity;
  replay.store_skipped_frames = true;  // the same store for every method: only the updates differ
  // What the relabeler needs of the store: physics states and stored labels (the oracle's).
  const RelabelerNeeds needs = method.relabeler->needs();
  replay.physics_state_dim = needs.physics_states ? spec.physics_state_dim : 0;
  replay.stored_labels = needs.stored_labels;
  replay.compression =
      spec.observation_kind == ObservationKind::Pixels ? parse_frame_compression(s.compression) : FrameCompression::None;
  ReplayStore store(replay);
  std::unique_ptr<DmcEnv> simulator;
  if (needs.physics_states) simulator = make_env(s.task, env_options_for(s));
  method.relabeler->attach({&store, simulator.get()});
  // Labels computed when windows close are part of an agent step's cost (the trainer's label_s).
  double label_seconds = 0.0;
  std::int64_t labelled_steps = 0;
  fill_store(s, spec, args.episodes, store, needs.physics_states, [&] {
    if (!needs.stored_labels) return;
    const Stopwatch watch;
    method.relabeler->on_windows_closed();
    label_seconds += watch.seconds();
    ++labelled_steps;
  });
  const double label_ms = labelled_steps > 0 ? label_seconds * 1e3 / static_cast<double>(labelled_steps) : 0.0;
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
    for (int i = 0; i < method.relabeler->extra_fits_per_update(); ++i) {
      {
        const ScopedPhase phase("sample");
        store.sample_d1(s.batch_size, sampler, extra_batch);
      }
      method.relabeler->fit(extra_batch);  // inside its marked idm_fit
    }
    for (int m = 0; m < s.extra_updates; ++m) {
      if (uses_skipped) {
        {
          const ScopedPhase phase("sample");
          store.sample_d2(s.batch_size, sampler, d2_batch);
        }
        const ScopedPhase phase("extra_critic");  // less its marked relabel
        method.relabeler->update_critic_on_skipped(d2_batch);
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

  // One action: the actor at batch 1 on a stored observation, as acting and evaluation run it.
  Observation observation;
  observation.kind = extra_batch.kind;
  if (pixels) {
    const std::size_t row = extra_batch.obs_pixels.size() / static_cast<std::size_t>(extra_batch.batch_size);
    observation.pixels.assign(extra_batch.obs_pixels.begin(), extra_batch.obs_pixels.begin() + row);
  } else {
    const std::size_t row = extra_batch.obs_states.size() / static_cast<std::size_t>(extra_batch.batch_size);
    observation.states.assign(extra_batch.obs_states.begin(), extra_batch.obs_states.begin() + row);
  }
  const int act_repeats = pixels ? 20 : 200;
  method.agent->act(observation, ActMode::Sample);
  Stopwatch act_watch;
  for (int i = 0; i < act_repeats; ++i) method.agent->act(observation, ActMode::Sample);
  const double act_ms = act_watch.seconds() * 1e3 / act_repeats;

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
  report["ms_per_agent_step"] = step_ms + label_ms;
  report["cpu_ms_per_agent_step"] = step_cpu_ms;  // all threads' CPU time
  nlohmann::ordered_json breakdown;
  double accounted = 0.0;
  for (const std::string& phase : kPhases) {
    breakdown[phase] = profile.seconds(phase) * 1e3 / steps;
    accounted += profile.seconds(phase);
  }
  breakdown["other"] = std::max(0.0, step_ms - accounted * 1e3 / steps);
  breakdown["label"] = label_ms;  // labels computed when the agent step's windows close (timed while filling)
  report["breakdown_ms"] = breakdown;
  report["critic_update_ms"] = critic_ms;
  report["act_ms"] = act_ms;
  // The sizes the cost scales with (experiments/sweep/cost_model.h).
  report["image_size"] = run.config.get_int("agent.image_size", 84);
  report["conv_filters"] = run.config.get_int("agent.conv_filters", 32);
  report["hidden_dim"] = run.config.get_int("agent.hidden_dim", 1024);
  if (args.profile > 0) report["critic_update_operators"] = operator_table;

  const std::string agent_name = method_spec_for(s).agent;
  if (agent_name == "sac" && args.rates) {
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

}  // namespace skipframe
