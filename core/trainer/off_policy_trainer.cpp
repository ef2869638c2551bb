#include "core/trainer/off_policy_trainer.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include <fstream>
#include <optional>
#include <sstream>

#include "buffers/observation_stacker.h"
#include "buffers/replay_store.h"
#include "core/atomic_file.h"
#include "core/binary_file.h"
#include "core/csv_log.h"
#include "core/errors.h"
#include "core/machine_description.h"
#include "core/stop_signals.h"
#include "core/text_file.h"
#include "core/trainer/checkpoint.h"
#include "core/trainer/evaluator.h"
#include "core/trainer/pseudo_action_probe.h"
#include "core/version.h"
#include "core/video_writer.h"
#include "envs/action_repeat.h"
#include "envs/random_actions.h"

namespace skipframe {
namespace {

// Separate, fixed streams per purpose, so that changing one consumer never shifts another (the
// evaluation env's seed: evaluation_seed, evaluator.h; the probe's: in_training_probe_seed,
// pseudo_action_probe.h, stream 3).
constexpr std::uint32_t kSeedActionStream = 1;
constexpr std::uint64_t kSamplingStream = 2;

constexpr char kStateTag[] = "skipframe trainer state";
constexpr std::uint32_t kStateVersion = 1;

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

// Then, on the rows of evaluation steps, the pseudo-action probe (run.probe_samples): the env
// step it was taken at and each candidate's state and pixel errors (NaN where not measured).
std::vector<std::string> probe_columns() {
  std::vector<std::string> columns = {"probe_env_step"};
  for (const char* error : {"state_error", "pixel_error"}) {
    for (const std::string& candidate : probe_candidate_names()) {
      columns.push_back(fmt::format("probe_{}_{}", candidate, error));
    }
  }
  return columns;
}

std::vector<std::string> train_columns() {
  std::vector<std::string> columns = kTrainCounterColumns;
  columns.insert(columns.end(), kTrainMetricColumns.begin(), kTrainMetricColumns.end());
  columns.insert(columns.end(), kTrainTailColumns.begin(), kTrainTailColumns.end());
  const std::vector<std::string> probe = probe_columns();
  columns.insert(columns.end(), probe.begin(), probe.end());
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

std::string engine_text(const std::mt19937_64& engine) {
  std::ostringstream out;
  out << engine;
  return out.str();
}

void engine_from_text(std::mt19937_64& engine, const std::string& text, const std::string& file) {
  std::istringstream in(text);
  in >> engine;
  if (in.fail()) usage_error("{} is corrupt: the sampler's generator state does not parse", file);
}

template <typename T>
void write_vector(BinaryFileWriter& out, const std::vector<T>& values) {
  out.write_value<std::uint64_t>(values.size());
  if (!values.empty()) out.write(values.data(), values.size() * sizeof(T));
}

template <typename T>
std::vector<T> read_vector(BinaryFileReader& in, std::uint64_t max_count) {
  const auto count = in.read_value<std::uint64_t>();
  if (count > max_count) usage_error("{} is corrupt: a list of {} values where at most {} fit", in.path().string(), count, max_count);
  std::vector<T> values(count);
  if (count > 0) in.read(values.data(), count * sizeof(T));
  return values;
}

// The first key whose value differs between two configs, as "key = a there, b here".
std::string first_difference(const Config& saved, const Config& current) {
  std::vector<std::string> keys = saved.keys();
  for (const std::string& key : current.keys()) keys.push_back(key);
  for (const std::string& key : keys) {
    const std::string there = saved.contains(key) ? saved.value_text(key) : "(absent)";
    const std::string here = current.contains(key) ? current.value_text(key) : "(absent)";
    if (there != here) return fmt::format("{} = {} in the checkpoint, {} now", key, there, here);
  }
  return "their texts differ";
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

ReplayOptions trainer_replay_options(const TrainerSettings& s, const EnvSpec& spec, bool uses_skipped_frames) {
  ReplayOptions replay = replay_options_for(spec, s.action_repeat);
  replay.frame_stack = s.frame_stack;
  replay.d1_capacity = s.d1_capacity;
  replay.d2_capacity = s.d2_capacity;
  replay.store_skipped_frames = uses_skipped_frames || s.skipped_frames == "store";
  replay.physics_state_dim = s.physics ? spec.physics_state_dim : 0;
  // Compression applies to pixel frames; state vectors are stored as they are.
  replay.compression = spec.observation_kind == ObservationKind::Pixels ? parse_frame_compression(s.compression)
                                                                         : FrameCompression::None;
  return replay;
}

EnvOptions env_options_for(const TrainerSettings& settings) {
  EnvOptions options;
  options.observation_kind = parse_observation_kind(settings.obs);
  options.image_height = options.image_width = settings.render_size;
  options.render_quality = parse_render_quality(settings.render_quality);
  return options;
}


OffPolicyTrainer::OffPolicyTrainer(const TrainerSettings& settings, Agent& agent, Relabeler& relabeler,
                                   const std::filesystem::path& run_dir, TrainerOptions options)
    : settings_(settings),
      agent_(agent),
      relabeler_(relabeler),
      run_dir_(run_dir),
      options_(std::move(options)),
      seed_actions_(static_cast<std::uint32_t>(settings.seed) + kSeedActionStream),
      sampler_(static_cast<std::uint64_t>(settings.seed) + kSamplingStream) {
  const TrainerSettings& s = settings_;
  if (s.video) video_encoder_ = std::make_unique<VideoEncoder>(find_video_encoder());
  env_ = make_env(s.task, env_options_for(s));
  eval_env_ = make_env(s.task, env_options_for(s));
  repeat_ = std::make_unique<ActionRepeat>(*env_, s.action_repeat);
  uses_skipped_ = relabeler_.uses_skipped_frames();
  store_ = std::make_unique<ReplayStore>(trainer_replay_options(s, env_->spec(), uses_skipped_));
  stacker_ = std::make_unique<ObservationStacker>(env_->spec(), s.frame_stack);
}

OffPolicyTrainer::~OffPolicyTrainer() = default;

TrainingSummary OffPolicyTrainer::summary() const {
  TrainingSummary summary;
  summary.final_eval_return = counters_.final_eval_return;
  summary.best_eval_return = counters_.best_eval_return;
  summary.env_steps = counters_.env_steps;
  summary.agent_steps = counters_.agent_steps;
  summary.updates = counters_.updates;
  summary.wall_s = wall_seconds();
  return summary;
}

void OffPolicyTrainer::start_episode() {
  episode_start_random_ = env_->random().serialize();
  episode_actions_.clear();
  const TimeStep first = repeat_->reset();
  env_state_ = first.state;
  stacker_->reset(first);
  store_->begin_episode(first);
  counters_.episode_return = 0.0;
}

void OffPolicyTrainer::start_fresh() {
  const TrainerSettings& s = settings_;
  eval_log_ = std::make_unique<CsvLog>(run_dir_ / "eval.csv", kEvalColumns);
  train_log_ = std::make_unique<CsvLog>(run_dir_ / "train.csv", train_columns());
  timing_log_ = std::make_unique<CsvLog>(run_dir_ / "timing.csv", PhaseTimes::columns());
  counters_ = Counters{};
  counters_.best_eval_return = -std::numeric_limits<double>::infinity();
  counters_.next_log = s.log_every;
  counters_.next_checkpoint = s.checkpoint_every > 0 ? s.checkpoint_every : std::numeric_limits<std::int64_t>::max();
  env_->random().seed(static_cast<std::uint32_t>(s.seed));  // reset(seed) is seed() + reset()
  start_episode();
  run_evaluation();
  counters_.next_eval = s.eval_every;
}

void OffPolicyTrainer::agent_step() {
  const TrainerSettings& s = settings_;
  const bool seeding = counters_.agent_steps < s.seed_agent_steps;
  std::vector<double> action;
  if (seeding) {
    action = uniform_random_action(env_->spec(), seed_actions_);
  } else {
    const ScopedPhaseTime time(phase_times_, TrainPhase::Act);
    action = agent_.act(stacker_->observation(), ActMode::Sample);
  }
  // The store keeps actions as float32. Applying exactly the stored value makes every stored
  // transition replayable bit for bit (the probe's recorded sequence): the seed phase's uniform
  // draws are float64, SAC's actions are float32 already.
  for (double& value : action) value = static_cast<double>(static_cast<float>(value));
  // Methods that never read D2 render only the decision frames: plain SAC does not pay K renders.
  const Stopwatch env_watch;
  const AgentStep step =
      repeat_->step(action, store_->options().store_skipped_frames ? FrameRendering::All : FrameRendering::LastOnly);
  phase_times_.add(TrainPhase::Env, env_watch.seconds());
  episode_actions_.push_back(action);
  env_state_ = step.final_frame().state;
  {
    const ScopedPhaseTime time(phase_times_, TrainPhase::Store);
    store_->add_agent_step(step);
  }
  counters_.env_steps += static_cast<std::int64_t>(step.frames.size());
  ++counters_.agent_steps;
  counters_.episode_return += step.reward;
  if (!step.last) stacker_->push(step.final_frame());

  if (counters_.agent_steps == s.seed_agent_steps && relabeler_.needs_inverse_dynamics()) pretrain_inverse_dynamics();
  if (counters_.agent_steps > s.seed_agent_steps) update();

  if (step.last) {
    ++counters_.episodes;
    counters_.returns_since_log += counters_.episode_return;
    ++counters_.episodes_since_log;
    start_episode();
  }
}

void OffPolicyTrainer::update() {
  const TrainerSettings& s = settings_;
  const ScopedPhaseTime time(phase_times_, TrainPhase::Update);
  store_->sample_d1(s.batch_size, sampler_, d1_batch_);
  metrics_.add(agent_.update(d1_batch_, counters_.agent_steps));
  ++counters_.updates;
  for (int m = 0; m < s.extra_updates; ++m) {
    if (uses_skipped_) {
      store_->sample_d2(s.batch_size, sampler_, d2_batch_);
      metrics_.add(relabeler_.update_critic_on_skipped(d2_batch_, agent_), "extra_");
      metrics_.add("pseudo_action_distance", distance_to_window_average(d2_batch_));
    } else {
      store_->sample_d1(s.batch_size, sampler_, extra_batch_);
      metrics_.add(agent_.update_critic(extra_batch_), "extra_");
    }
    ++counters_.updates;
  }
}

TrainingSummary OffPolicyTrainer::stop_early() {
  // How to continue is the command's to say (it knows the directory); this says what was kept.
  const bool checkpoint = !pretraining_stopped_;
  if (checkpoint) {
    save_checkpoint();
    fmt::print(stderr, "[{}] stopped by signal {} at env step {}: checkpoint written\n", settings_.task,
               stop_signal(), counters_.env_steps);
  } else {
    fmt::print(stderr, "[{}] stopped by signal {} during the IDM pre-training: the last checkpoint{} stands\n",
               settings_.task, stop_signal(),
               checkpointed_env_steps_ >= 0 ? fmt::format(" (env step {})", checkpointed_env_steps_) : " (none yet)");
  }
  TrainingSummary result = summary();
  result.stopped_by_signal = stop_signal();
  result.checkpoint_at_stop = checkpoint;
  return result;
}

void OffPolicyTrainer::pretrain_inverse_dynamics() {
  const ScopedPhaseTime time(phase_times_, TrainPhase::IdmPretrain);
  for (int i = 0; i < settings_.idm_pretrain_steps; ++i) {
    // Pre-training is not checkpointed mid-way: a stop abandons it (the resume redoes it).
    if (stop_signal() != 0) {
      pretraining_stopped_ = true;
      return;
    }
    store_->sample_d1(settings_.batch_size, sampler_, d1_batch_);
    metrics_.add(relabeler_.fit(d1_batch_, agent_));
  }
}

void OffPolicyTrainer::write_train_row() {
  Counters& c = counters_;
  std::vector<double> row = {static_cast<double>(c.env_steps), static_cast<double>(c.agent_steps),
                             static_cast<double>(c.updates), static_cast<double>(c.episodes),
                             c.episodes_since_log > 0 ? c.returns_since_log / c.episodes_since_log : std::nan("")};
  for (const std::string& column : kTrainMetricColumns) row.push_back(metrics_.mean(column));
  const double seconds = since_log_.seconds();
  row.push_back(static_cast<double>(store_->d1_size()));
  row.push_back(static_cast<double>(store_->has_d2() ? store_->d2_size() : 0));
  row.push_back(seconds > 0 ? (c.env_steps - c.env_steps_at_log) / seconds : 0.0);
  row.push_back(wall_seconds());
  const std::size_t probe_values = probe_columns().size();
  if (probe_row_.size() == probe_values) {
    row.insert(row.end(), probe_row_.begin(), probe_row_.end());
  } else {
    row.insert(row.end(), probe_values, std::nan(""));
  }
  probe_row_.clear();
  train_log_->write(row);
  c.train_rows = train_log_->rows();
  timing_log_->write(phase_times_.row(static_cast<double>(c.env_steps), seconds));
  phase_times_.clear();
  metrics_.clear();
  c.returns_since_log = 0.0;
  c.episodes_since_log = 0;
  c.env_steps_at_log = c.env_steps;
  since_log_.restart();
}

void OffPolicyTrainer::run_probe() {
  const TrainerSettings& s = settings_;
  if (s.probe_samples < 1 || !probe_unavailable_reason(*store_).empty()) return;
  const ScopedPhaseTime time(phase_times_, TrainPhase::Probe);
  if (!probe_env_) probe_env_ = make_env(s.task, env_options_for(s));
  ProbeOptions options;
  options.samples = s.probe_samples;
  options.pixel_samples = s.probe_pixel_samples;
  options.include_best = s.probe_best;
  options.scale = parse_probe_scale(s.probe_scale, "run.probe_scale");
  // Its own stream, so training never sees the probe's draws (in_training_probe_seed).
  options.seed = in_training_probe_seed(s.seed, counters_.env_steps);
  const ProbeResult result = probe_pseudo_actions(*store_, *probe_env_, agent_, options);
  probe_row_ = {static_cast<double>(counters_.env_steps)};
  for (const bool pixel : {false, true}) {
    for (const std::string& candidate : probe_candidate_names()) {
      const auto found = result.candidates.find(candidate);
      double value = std::nan("");
      if (found != result.candidates.end()) {
        if (!pixel) value = found->second.state_error;
        else if (found->second.pixel_error) value = *found->second.pixel_error;
      }
      probe_row_.push_back(value);
    }
  }
}

void OffPolicyTrainer::run_evaluation() {
  const TrainerSettings& s = settings_;
  Counters& c = counters_;
  const ScopedPhaseTime time(phase_times_, TrainPhase::Eval);
  std::unique_ptr<VideoWriter> video;
  FrameRecorder record;
  std::filesystem::path video_path;
  if (video_encoder_) {
    const EnvSpec& spec = eval_env_->spec();
    std::filesystem::create_directories(run_dir_ / "videos");
    video_path = run_dir_ / "videos" / fmt::format("eval_{}.mp4", c.env_steps);
    video = open_evaluation_video(video_path, spec, s.render_size, s.action_repeat, *video_encoder_);
    record = [&video](const std::uint8_t* chw) { video->add_frame_chw(chw); };
  }
  const EvaluationResult result = evaluate(agent_, *eval_env_, s.action_repeat, s.frame_stack, s.eval_episodes,
                                           evaluation_seed(s.seed), record);
  if (video && video->frames() > 0) {
    try {
      video->finish();
    } catch (const UsageError& e) {
      fmt::print(stderr, "[{}] warning: no video at env step {}: {}\n", s.task, c.env_steps, e.what());
    }
  }
  eval_log_->write({static_cast<double>(c.env_steps), result.return_mean, result.return_std, result.return_min,
                    result.return_max, wall_seconds(), static_cast<double>(c.updates)});
  c.eval_rows = eval_log_->rows();
  c.final_eval_return = result.return_mean;
  c.best_eval_return = std::max(c.best_eval_return, result.return_mean);
  c.last_eval_step = c.env_steps;
  fmt::print(stderr, "[{}] eval at env step {}: return {:.1f} ± {:.1f}\n", s.task, c.env_steps, result.return_mean,
             result.return_std);
}

void OffPolicyTrainer::print_progress() {
  const Counters& c = counters_;
  progress_rate_.observe(c.env_steps, since_start_.seconds(), c.updates > 0);
  if (since_progress_.seconds() < 10.0) return;
  // The seed phase runs several times faster than learning (progress_rate.h): an ETA from its
  // rate would promise a fraction of the real time.
  const std::string eta = c.updates > 0 ? "ETA " + format_duration(progress_rate_.seconds_until(settings_.env_steps))
                                        : std::string("seed phase, ETA once updates start");
  fmt::print(stderr, "[{}] env step {}/{} ({:.0f}%) | {:.0f} env steps/s | {} | last eval {:.1f}\n", settings_.task,
             c.env_steps, settings_.env_steps, 100.0 * c.env_steps / settings_.env_steps,
             progress_rate_.steps_per_second(), eta, c.final_eval_return);
  since_progress_.restart();
}

void OffPolicyTrainer::save_checkpoint() {
  const ScopedPhaseTime time(phase_times_, TrainPhase::Checkpoint);
  const Stopwatch timer;
  Counters& c = counters_;
  c.wall_before = wall_seconds();
  wall_.restart();
  const auto write_files = [&](const std::filesystem::path& dir) {
    agent_.save((dir / "agent.pt").string());
    store_->save(dir / "replay.bin");
    write_file_atomically(dir / "config.toml", options_.config_text);
    BinaryFileWriter out(dir / "trainer.bin");
    out.write_string(kStateTag);
    out.write_value(kStateVersion);
    out.write_value(c);
    out.write_string(seed_actions_.serialize());
    out.write_string(engine_text(sampler_));
    metrics_.save(out);
    out.write_string(episode_start_random_);
    out.write_string(env_->random().serialize());
    out.write_value<std::uint64_t>(episode_actions_.size());
    for (const std::vector<double>& action : episode_actions_) write_vector(out, action);
    write_vector(out, env_state_);
    const Observation& observation = stacker_->observation();
    write_vector(out, observation.pixels);
    write_vector(out, observation.states);
    out.commit();
  };
  nlohmann::json info;
  info["env_step"] = c.env_steps;
  info["agent_step"] = c.agent_steps;
  info["finished"] = c.env_steps >= settings_.env_steps;
  const std::uint64_t bytes = write_checkpoint(run_dir_, write_files, info);
  checkpointed_env_steps_ = c.env_steps;
  fmt::print(stderr, "[{}] checkpoint at env step {}: {:.1f} MB in {:.2f} s\n", settings_.task, c.env_steps,
             bytes / 1e6, timer.seconds());
}

void OffPolicyTrainer::restore() {
  const TrainerSettings& s = settings_;
  const std::optional<std::filesystem::path> found = find_checkpoint(run_dir_);
  if (!found) usage_error("cannot resume {}: it has no checkpoint", run_dir_.string());
  const std::filesystem::path& dir = *found;

  // Settings first: a checkpoint of other settings would load into the wrong shapes, or worse, fit.
  if (!options_.config_text.empty()) {
    // A checkpoint written before a setting existed lacks its key; resolving it gives that key
    // its default, so that runs begun by an older binary resume (the settings it did write must
    // still match).
    const std::string saved_file = (dir / "config.toml").string();
    Config saved = Config::parse(read_text_file(saved_file), saved_file);
    if (options_.resolve_saved_config) {
      try {
        saved = options_.resolve_saved_config(saved);
      } catch (const UsageError& e) {
        usage_error("cannot resume {}: the settings of its checkpoint ({}) do not resolve: {}", run_dir_.string(),
                    saved_file, e.what());
      }
    }
    const Config current = Config::parse(options_.config_text, "config.toml");
    if (!(saved == current)) {
      usage_error("cannot resume {}: its config.toml is not the one the checkpoint was written with ({})",
                  run_dir_.string(), first_difference(saved, current));
    }
  }

  // Read everything before changing anything in the run directory.
  Counters c;
  std::string seed_actions_text, sampler_text, episode_start, env_random;
  std::vector<std::vector<double>> actions;
  std::vector<double> env_state;
  std::vector<std::uint8_t> pixels;
  std::vector<float> states;
  {
    BinaryFileReader in(dir / "trainer.bin");
    const std::string file = (dir / "trainer.bin").string();
    if (in.read_string(64) != kStateTag) usage_error("{} is not a skipframe trainer state", file);
    const auto version = in.read_value<std::uint32_t>();
    if (version != kStateVersion) usage_error("{} is trainer state format {}; this build reads {}", file, version, kStateVersion);
    c = in.read_value<Counters>();
    seed_actions_text = in.read_string();
    sampler_text = in.read_string();
    metrics_.load(in);
    episode_start = in.read_string();
    env_random = in.read_string();
    const auto count = in.read_value<std::uint64_t>();
    if (count > static_cast<std::uint64_t>(env_->spec().episode_steps)) usage_error("{} is corrupt: episode actions", file);
    for (std::uint64_t i = 0; i < count; ++i) actions.push_back(read_vector<double>(in, env_->spec().action_dim));
    env_state = read_vector<double>(in, 1 << 20);
    pixels = read_vector<std::uint8_t>(in, 1ull << 32);
    states = read_vector<float>(in, 1 << 24);
    seed_actions_.deserialize(seed_actions_text);
    engine_from_text(sampler_, sampler_text, file);
  }
  agent_.load((dir / "agent.pt").string());
  store_->load(dir / "replay.bin");

  // The open episode: reset from the generator state before its reset, replay its actions on the
  // physics (no rendering), and check that this reaches the saved state exactly.
  env_->random().deserialize(episode_start);
  TimeStep last = repeat_->reset();
  for (const std::vector<double>& action : actions) {
    for (int k = 0; k < s.action_repeat && !last.last(); ++k) last = env_->step(action, false);
  }
  if (last.state != env_state || env_->random().serialize() != env_random) {
    usage_error("cannot resume {}: replaying the open episode's {} actions did not reach the checkpoint's env state "
                "(was the checkpoint written by another build or machine?)",
                run_dir_.string(), actions.size());
  }
  episode_start_random_ = episode_start;
  episode_actions_ = std::move(actions);
  env_state_ = std::move(env_state);
  // The stacker from its F frames, oldest first: reset() to the oldest, then push the others.
  const int frames = s.frame_stack;
  const std::size_t per_frame = env_->spec().observation_kind == ObservationKind::Pixels
                                    ? env_->spec().frame_bytes()
                                    : static_cast<std::size_t>(env_->spec().state_dim);
  const std::size_t stored = env_->spec().observation_kind == ObservationKind::Pixels ? pixels.size() : states.size();
  if (stored != per_frame * frames) usage_error("{} is corrupt: the observation stack", (dir / "trainer.bin").string());
  // From states, the stack's newest frame is the replayed env's observation: a checkpoint whose
  // saved stack says otherwise would hand the agent values no env produced (a NaN action at the
  // first step). Pixel frames would need a render to compare, which replay skips.
  if (env_->spec().observation_kind == ObservationKind::States) {
    const float* newest = states.data() + (frames - 1) * per_frame;
    for (std::size_t i = 0; i < per_frame; ++i) {
      if (!(newest[i] == static_cast<float>(last.state[i]))) {
        usage_error("{} is corrupt: its observation value {} is {}, the replayed episode's is {}",
                    (dir / "trainer.bin").string(), i, newest[i], static_cast<float>(last.state[i]));
      }
    }
  }
  for (int f = 0; f < frames; ++f) {
    TimeStep frame;
    if (env_->spec().observation_kind == ObservationKind::Pixels) {
      frame.pixels.assign(pixels.begin() + f * per_frame, pixels.begin() + (f + 1) * per_frame);
    } else {
      frame.state.assign(states.begin() + f * per_frame, states.begin() + (f + 1) * per_frame);
    }
    if (f == 0) stacker_->reset(frame);
    else stacker_->push(frame);
  }

  // Now the directory: drop what a killed process left behind, then cut the logs back to the rows
  // the checkpoint had written.
  remove_checkpoint_temporaries(run_dir_);
  std::error_code ignored;
  if (std::filesystem::is_directory(run_dir_ / "videos")) {
    for (const auto& entry : std::filesystem::directory_iterator(run_dir_ / "videos", ignored)) {
      if (entry.path().filename().string().find(".tmp-") != std::string::npos ||
          entry.path().filename().string().find(".log-") != std::string::npos) {
        std::filesystem::remove(entry.path(), ignored);
      }
    }
  }
  eval_log_ = std::make_unique<CsvLog>(run_dir_ / "eval.csv", kEvalColumns, true, c.eval_rows);
  train_log_ = std::make_unique<CsvLog>(run_dir_ / "train.csv", train_columns(), true, c.train_rows);
  // A run begun before timing.csv existed starts one here; otherwise its rows up to the checkpoint stay.
  const std::filesystem::path timing = run_dir_ / "timing.csv";
  timing_log_ = std::filesystem::exists(timing)
                    ? std::make_unique<CsvLog>(timing, PhaseTimes::columns(), true, csv_rows_up_to(timing, c.env_steps))
                    : std::make_unique<CsvLog>(timing, PhaseTimes::columns());
  counters_ = c;
  checkpointed_env_steps_ = c.env_steps;
  wall_.restart();
  since_log_.restart();
  fmt::print(stderr, "[{}] resumed from the checkpoint at env step {}\n", s.task, c.env_steps);
}

void OffPolicyTrainer::write_summary() {
  const TrainingSummary result = summary();
  nlohmann::ordered_json json;
  json["final_eval_return"] = result.final_eval_return;
  json["best_eval_return"] = result.best_eval_return;
  json["env_steps"] = result.env_steps;
  json["agent_steps"] = result.agent_steps;
  json["updates"] = result.updates;
  json["wall_s"] = result.wall_s;  // summed over the processes that trained it (resumes included)
  json["threads"] = settings_.threads;
  // Where it finished: `sweep` scales its estimates by the wall time of runs finished on the
  // machine it runs on (experiments/cost_calibration.h).
  json["machine"] = describe_machine();
  json["task"] = settings_.task;
  json["method"] = settings_.method;
  json["obs"] = settings_.obs;
  json["seed"] = settings_.seed;
  json["version"] = version();
  json["commit"] = git_commit();
  write_file_atomically(run_dir_ / "summary.json", json.dump(2) + "\n");
}

TrainingSummary OffPolicyTrainer::run() {
  const TrainerSettings& s = settings_;
  if (options_.resume) restore();
  else start_fresh();
  Counters& c = counters_;
  progress_rate_ = ProgressRate(c.env_steps);
  since_start_.restart();
  while (c.env_steps < s.env_steps) {
    agent_step();
    if (pretraining_stopped_) return stop_early();
    // The last step always evaluates; its probe goes into the train.csv row of the same step.
    const bool evaluate_now = c.env_steps >= c.next_eval || c.env_steps >= s.env_steps;
    if (evaluate_now) run_probe();
    if (c.env_steps >= c.next_log || !probe_row_.empty()) {
      write_train_row();
      while (c.next_log <= c.env_steps) c.next_log += s.log_every;
    }
    if (evaluate_now) {
      run_evaluation();
      while (c.next_eval <= c.env_steps) c.next_eval += s.eval_every;
    }
    if (c.env_steps >= c.next_checkpoint) {
      while (c.next_checkpoint <= c.env_steps) c.next_checkpoint += s.checkpoint_every;
      if (c.env_steps < s.env_steps) save_checkpoint();  // the final one follows below
    } else if (s.checkpoint_every_s > 0.0 && wall_.seconds() >= s.checkpoint_every_s && c.env_steps < s.env_steps) {
      save_checkpoint();  // wall_ counts from the last checkpoint (or this process's start)
    }
    print_progress();
    if (stop_signal() != 0) return stop_early();
  }
  if (c.last_eval_step != c.env_steps) run_evaluation();
  if (c.env_steps_at_log != c.env_steps) write_train_row();
  // Always one at the end, so a finished run's agent and buffers can be loaded again.
  if (checkpointed_env_steps_ != c.env_steps) save_checkpoint();
  write_summary();
  return summary();
}

}  // namespace skipframe
