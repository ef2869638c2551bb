#include "core/trainer/off_policy_trainer.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "buffers/observation_stacker.h"
#include "buffers/replay_store.h"
#include "core/atomic_file.h"
#include "core/csv_log.h"
#include "core/errors.h"
#include "core/stopwatch.h"
#include "core/trainer/evaluator.h"
#include "core/trainer/metrics_average.h"
#include "core/version.h"
#include "envs/action_repeat.h"
#include "envs/random_actions.h"

namespace skipframe {
namespace {

// Separate, fixed streams per purpose, so that changing one consumer never shifts another.
constexpr std::uint32_t kEvalSeedOffset = 100000;
constexpr std::uint32_t kSeedActionStream = 1;
constexpr std::uint64_t kSamplingStream = 2;

const std::vector<std::string> kEvalColumns = {"env_step", "episode_return_mean", "episode_return_std",
                                               "episode_return_min", "episode_return_max", "wall_s", "updates"};

// train.csv: counters, then the means of the update metrics since the previous row (NaN when the
// method has no such metric or no update happened), then buffer sizes and throughput.
const std::vector<std::string> kTrainCounterColumns = {"env_step", "agent_step", "updates", "episodes",
                                                       "episode_return"};
const std::vector<std::string> kTrainMetricColumns = {
    "critic_loss",  "critic_target_q", "actor_loss",       "alpha_loss", "alpha",
    "actor_entropy", "idm_loss",       "extra_critic_loss", "pseudo_action_distance"};
const std::vector<std::string> kTrainTailColumns = {"d1_size", "d2_size", "env_steps_per_s", "wall_s"};

std::vector<std::string> train_columns() {
  std::vector<std::string> columns = kTrainCounterColumns;
  columns.insert(columns.end(), kTrainMetricColumns.begin(), kTrainMetricColumns.end());
  columns.insert(columns.end(), kTrainTailColumns.begin(), kTrainTailColumns.end());
  return columns;
}

// Mean L2 distance between a D2 batch's pseudo-actions and its window averages: how far the
// relabeler's labels are from prior work's.
double distance_to_window_average(const TransitionBatch& batch) {
  double total = 0.0;
  const int a = batch.action_dim;
  for (int i = 0; i < batch.batch_size; ++i) {
    const float w = batch.window_first_weights[i];
    double squared = 0.0;
    for (int j = 0; j < a; ++j) {
      const double average =
          w * batch.window_first_actions[i * a + j] + (1.0f - w) * batch.window_second_actions[i * a + j];
      const double difference = batch.actions[i * a + j] - average;
      squared += difference * difference;
    }
    total += std::sqrt(squared);
  }
  return batch.batch_size > 0 ? total / batch.batch_size : 0.0;
}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = static_cast<long>(seconds);
  if (s >= 3600) return fmt::format("{}h{:02d}m", s / 3600, (s % 3600) / 60);
  if (s >= 60) return fmt::format("{}m{:02d}s", s / 60, s % 60);
  return fmt::format("{}s", s);
}

}  // namespace

TrainerSettings resolve_trainer_settings(TrainerSettings s, const EnvSpec& spec, int method_extra_updates) {
  if (s.action_repeat == 0) s.action_repeat = spec.default_action_repeat;
  if (s.frame_stack == 0) s.frame_stack = s.obs == "pixels" ? 3 : 1;
  if (s.d2_capacity == 0) s.d2_capacity = std::max(1, s.action_repeat - 1) * 100000;
  if (s.extra_updates < 0) s.extra_updates = method_extra_updates;
  if (s.idm_pretrain_steps < 0) s.idm_pretrain_steps = s.seed_agent_steps;
  return s;
}

void check_trainer_settings(const TrainerSettings& s, const EnvSpec& spec, bool uses_skipped_frames) {
  if (s.action_repeat < 1 || s.action_repeat > spec.episode_steps) {
    usage_error("env.action_repeat = {} is out of range for {}: it must be in 1..{} (its episode length)",
                s.action_repeat, s.task, spec.episode_steps);
  }
  if (uses_skipped_frames && s.action_repeat < 2) {
    usage_error("method {} learns from skipped frames, which need env.action_repeat >= 2 (it is {})", s.method,
                s.action_repeat);
  }
  if (s.batch_size > s.seed_agent_steps) {
    usage_error("train.batch_size = {} is larger than train.seed_agent_steps = {}: the first update would sample "
                "more transitions than D1 holds",
                s.batch_size, s.seed_agent_steps);
  }
  if (s.batch_size > s.d1_capacity) {
    usage_error("train.batch_size = {} is larger than buffer.d1_capacity = {}", s.batch_size, s.d1_capacity);
  }
  if (uses_skipped_frames && s.batch_size > s.d2_capacity) {
    usage_error("train.batch_size = {} is larger than buffer.d2_capacity = {}", s.batch_size, s.d2_capacity);
  }
}

EnvOptions env_options_for(const TrainerSettings& settings) {
  EnvOptions options;
  options.observation_kind = parse_observation_kind(settings.obs);
  options.image_height = options.image_width = settings.render_size;
  options.render_quality = parse_render_quality(settings.render_quality);
  return options;
}

OffPolicyTrainer::OffPolicyTrainer(const TrainerSettings& settings, Agent& agent, Relabeler& relabeler,
                                   const std::filesystem::path& run_dir)
    : settings_(settings), agent_(agent), relabeler_(relabeler), run_dir_(run_dir) {}

TrainingSummary OffPolicyTrainer::run() {
  const TrainerSettings& s = settings_;
  const Stopwatch wall;
  const auto env = make_env(s.task, env_options_for(s));
  const auto eval_env = make_env(s.task, env_options_for(s));
  const EnvSpec& spec = env->spec();
  ActionRepeat repeat(*env, s.action_repeat);

  const bool uses_skipped = relabeler_.uses_skipped_frames();
  ReplayOptions replay = replay_options_for(spec, s.action_repeat);
  replay.frame_stack = s.frame_stack;
  replay.d1_capacity = s.d1_capacity;
  replay.d2_capacity = s.d2_capacity;
  replay.store_skipped_frames = uses_skipped;
  // Compression applies to pixel frames; state vectors are stored as they are.
  replay.compression = spec.observation_kind == ObservationKind::Pixels ? parse_frame_compression(s.compression)
                                                                         : FrameCompression::None;
  ReplayStore store(replay);
  // Methods that never read D2 render only the decision frames: plain SAC does not pay K renders.
  const FrameRendering rendering = uses_skipped ? FrameRendering::All : FrameRendering::LastOnly;

  CsvLog eval_log(run_dir_ / "eval.csv", kEvalColumns);
  CsvLog train_log(run_dir_ / "train.csv", train_columns());

  RandomState seed_actions(static_cast<std::uint32_t>(s.seed) + kSeedActionStream);
  std::mt19937_64 sampler(static_cast<std::uint64_t>(s.seed) + kSamplingStream);
  ObservationStacker stacker(spec, s.frame_stack);
  TransitionBatch d1_batch, d2_batch, extra_batch;
  MetricsAverage metrics;

  TrainingSummary summary;
  summary.best_eval_return = -std::numeric_limits<double>::infinity();
  std::int64_t episodes = 0, next_eval = 0, next_log = s.log_every, last_eval_step = -1;
  double episode_return = 0.0, returns_since_log = 0.0;
  int episodes_since_log = 0;
  Stopwatch since_progress, since_log;
  std::int64_t env_steps_at_log = 0;

  auto run_evaluation = [&] {
    const EvaluationResult result = evaluate(agent_, *eval_env, s.action_repeat, s.frame_stack, s.eval_episodes,
                                             static_cast<std::uint32_t>(s.seed) + kEvalSeedOffset);
    eval_log.write({static_cast<double>(summary.env_steps), result.return_mean, result.return_std, result.return_min,
                    result.return_max, wall.seconds(), static_cast<double>(summary.updates)});
    summary.final_eval_return = result.return_mean;
    summary.best_eval_return = std::max(summary.best_eval_return, result.return_mean);
    last_eval_step = summary.env_steps;
    fmt::print(stderr, "[{}] eval at env step {}: return {:.1f} ± {:.1f}\n", s.task, summary.env_steps,
               result.return_mean, result.return_std);
  };

  auto start_episode = [&](const TimeStep& first) {
    stacker.reset(first);
    store.begin_episode(first);
    episode_return = 0.0;
  };

  auto update = [&] {
    store.sample_d1(s.batch_size, sampler, d1_batch);
    metrics.add(agent_.update(d1_batch, summary.agent_steps));
    ++summary.updates;
    for (int m = 0; m < s.extra_updates; ++m) {
      if (uses_skipped) {
        store.sample_d2(s.batch_size, sampler, d2_batch);
        metrics.add(relabeler_.update_critic_on_skipped(d2_batch, agent_), "extra_");
        metrics.add("pseudo_action_distance", distance_to_window_average(d2_batch));
      } else {
        store.sample_d1(s.batch_size, sampler, extra_batch);
        metrics.add(agent_.update_critic(extra_batch), "extra_");
      }
      ++summary.updates;
    }
  };

  auto pretrain_inverse_dynamics = [&] {
    for (int i = 0; i < s.idm_pretrain_steps; ++i) {
      store.sample_d1(s.batch_size, sampler, d1_batch);
      metrics.add(relabeler_.fit(d1_batch, agent_));
    }
  };

  auto write_train_row = [&] {
    std::vector<double> row = {static_cast<double>(summary.env_steps), static_cast<double>(summary.agent_steps),
                               static_cast<double>(summary.updates), static_cast<double>(episodes),
                               episodes_since_log > 0 ? returns_since_log / episodes_since_log : std::nan("")};
    for (const std::string& column : kTrainMetricColumns) row.push_back(metrics.mean(column));
    const double seconds = since_log.seconds();
    row.push_back(static_cast<double>(store.d1_size()));
    row.push_back(static_cast<double>(store.has_d2() ? store.d2_size() : 0));
    row.push_back(seconds > 0 ? (summary.env_steps - env_steps_at_log) / seconds : 0.0);
    row.push_back(wall.seconds());
    train_log.write(row);
    metrics.clear();
    returns_since_log = 0.0;
    episodes_since_log = 0;
    env_steps_at_log = summary.env_steps;
    since_log.restart();
  };

  start_episode(repeat.reset(static_cast<std::uint32_t>(s.seed)));
  run_evaluation();
  next_eval = s.eval_every;
  while (summary.env_steps < s.env_steps) {
    const bool seeding = summary.agent_steps < s.seed_agent_steps;
    const std::vector<double> action =
        seeding ? uniform_random_action(spec, seed_actions) : agent_.act(stacker.observation(), ActMode::Sample);
    const AgentStep step = repeat.step(action, rendering);
    store.add_agent_step(step);
    summary.env_steps += static_cast<std::int64_t>(step.frames.size());
    ++summary.agent_steps;
    episode_return += step.reward;
    if (!step.last) stacker.push(step.final_frame());

    if (summary.agent_steps == s.seed_agent_steps && relabeler_.needs_inverse_dynamics()) pretrain_inverse_dynamics();
    if (summary.agent_steps > s.seed_agent_steps) update();

    if (step.last) {
      ++episodes;
      returns_since_log += episode_return;
      ++episodes_since_log;
      start_episode(repeat.reset());
    }
    if (summary.env_steps >= next_log) {
      write_train_row();
      while (next_log <= summary.env_steps) next_log += s.log_every;
    }
    if (summary.env_steps >= next_eval) {
      run_evaluation();
      while (next_eval <= summary.env_steps) next_eval += s.eval_every;
    }
    if (since_progress.seconds() >= 10.0) {
      const double rate = summary.env_steps / wall.seconds();
      fmt::print(stderr, "[{}] env step {}/{} ({:.0f}%) | {:.0f} env steps/s | ETA {} | last eval {:.1f}\n", s.task,
                 summary.env_steps, s.env_steps, 100.0 * summary.env_steps / s.env_steps, rate,
                 format_duration((s.env_steps - summary.env_steps) / rate), summary.final_eval_return);
      since_progress.restart();
    }
  }
  if (last_eval_step != summary.env_steps) run_evaluation();
  if (env_steps_at_log != summary.env_steps) write_train_row();

  summary.wall_s = wall.seconds();
  nlohmann::ordered_json json;
  json["final_eval_return"] = summary.final_eval_return;
  json["best_eval_return"] = summary.best_eval_return;
  json["env_steps"] = summary.env_steps;
  json["agent_steps"] = summary.agent_steps;
  json["updates"] = summary.updates;
  json["wall_s"] = summary.wall_s;
  json["task"] = s.task;
  json["method"] = s.method;
  json["obs"] = s.obs;
  json["seed"] = s.seed;
  json["version"] = version();
  json["commit"] = git_commit();
  write_file_atomically(run_dir_ / "summary.json", json.dump(2) + "\n");
  return summary;
}

}  // namespace skipframe
