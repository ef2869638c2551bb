// `skipframe bench buffer --task T --k K --d1 N --d2 N --render-size S [--compress C] --json`:
// fills a ReplayStore to capacity with real frames rendered from the task, then reports its
// memory, fill rate and the cost of sampling a batch from D1 and from D2, next to the cost of the
// reference code's layout (full obs and next_obs stacks copied per transition).
//
// The frames: one random-policy episode of the task is rendered (--frames, default a whole
// episode) and cycled through to fill every episode of the store. Consecutive frames of a real
// episode are what the store's reference-frame compression sees in training; a few hundred frames
// cycled out of order would overstate or understate it.
#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <cstring>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "buffers/replay_store.h"
#include "core/util/atomic_file.h"
#include "core/util/errors.h"
#include "core/util/machine_load.h"
#include "core/util/process_memory.h"
#include "core/util/stopwatch.h"
#include "core/util/version.h"
#include "envs/dmc_env.h"
#include "envs/random_actions.h"
#include "experiments/cli/commands.h"
#include "experiments/bench/cycled_episode.h"

namespace skipframe {
namespace {

// Memory left to the machine (other processes, this one's rendering and indices) beyond the
// raw-frame estimate before a raw fill is refused, and below which a running fill stops.
constexpr std::int64_t kRawFillHeadroomBytes = std::int64_t{2} << 30;
constexpr std::int64_t kMinAvailableDuringFillBytes = std::int64_t{1} << 30;

struct BenchBufferArgs {
  std::string task;
  int k = 0;  // 0: the task's default
  std::int64_t d1 = kDefaultD1Capacity;
  std::int64_t d2 = -1;  // -1: (K-1) * 100000
  int render_size = 100;
  std::string compression = "none";
  int reference_interval = 100;
  bool decisions_only = false;
  int frames = 0;  // 0: one whole episode
  int batch_size = 128;
  int batches = 50;
  int naive_capacity = 2000;
  std::uint32_t seed = 0;
  bool json = false;
  std::string out;
};

struct SampleTiming {
  double mean_ms = 0.0;
  double median_ms = 0.0;
  double cpu_ms = 0.0;  // this thread's CPU time per batch: what a loaded, shared machine inflates least
};

double thread_cpu_seconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

template <typename SampleOnce>
SampleTiming time_batches(int batches, SampleOnce sample_once) {
  for (int i = 0; i < 3; ++i) sample_once();  // warm-up: first-touch of the batch arrays
  std::vector<double> ms;
  const double cpu_start = thread_cpu_seconds();
  for (int i = 0; i < batches; ++i) {
    Stopwatch watch;
    sample_once();
    ms.push_back(watch.seconds() * 1e3);
  }
  SampleTiming timing;
  timing.cpu_ms = (thread_cpu_seconds() - cpu_start) * 1e3 / batches;
  for (double value : ms) timing.mean_ms += value / batches;
  std::nth_element(ms.begin(), ms.begin() + batches / 2, ms.end());
  timing.median_ms = ms[batches / 2];
  return timing;
}

// The reference code's layout (utils.LSFReplayBuffer): every transition owns a copy of its obs
// and next_obs stacks; sampling copies them into the batch. Only its sampling cost is measured,
// on a small buffer: its memory is computed, never allocated.
class NaiveStackReplay {
 public:
  NaiveStackReplay(std::size_t capacity, std::size_t stack_bytes)
      : stack_bytes_(stack_bytes), obs_(capacity * stack_bytes), next_obs_(capacity * stack_bytes),
        capacity_(capacity) {}

  void set(std::size_t index, const std::uint8_t* obs, const std::uint8_t* next_obs) {
    std::memcpy(obs_.data() + index * stack_bytes_, obs, stack_bytes_);
    std::memcpy(next_obs_.data() + index * stack_bytes_, next_obs, stack_bytes_);
  }

  void sample(int batch_size, std::mt19937_64& generator, std::vector<std::uint8_t>& obs,
              std::vector<std::uint8_t>& next_obs) const {
    obs.resize(batch_size * stack_bytes_);
    next_obs.resize(batch_size * stack_bytes_);
    std::uniform_int_distribution<std::size_t> index(0, capacity_ - 1);
    for (int b = 0; b < batch_size; ++b) {
      const std::size_t i = index(generator);
      std::memcpy(obs.data() + b * stack_bytes_, obs_.data() + i * stack_bytes_, stack_bytes_);
      std::memcpy(next_obs.data() + b * stack_bytes_, next_obs_.data() + i * stack_bytes_, stack_bytes_);
    }
  }

 private:
  std::size_t stack_bytes_;
  std::vector<std::uint8_t> obs_, next_obs_;
  std::size_t capacity_;
};


nlohmann::ordered_json run_bench(const BenchBufferArgs& args) {
  EnvOptions env_options;
  env_options.observation_kind = ObservationKind::Pixels;
  env_options.image_height = env_options.image_width = args.render_size;
  const auto env = make_env(args.task, env_options);
  const EnvSpec& spec = env->spec();

  ReplayOptions options = replay_options_for(spec, args.k > 0 ? args.k : spec.default_action_repeat);
  options.d1_capacity = args.d1;
  if (args.d2 >= 0) options.d2_capacity = args.d2;
  options.compression = parse_frame_compression(args.compression, "--compress");
  options.reference_interval = args.reference_interval;
  options.store_skipped_frames = !args.decisions_only;
  validate(options);
  if (args.batch_size < 1) usage_error("--batch-size {} is out of range: it must be >= 1", args.batch_size);
  if (args.batches < 1) usage_error("--batches {} is out of range: it must be >= 1", args.batches);
  if (args.naive_capacity < 1) usage_error("--naive-capacity {} is out of range: it must be >= 1", args.naive_capacity);
  const std::int64_t available = available_memory_bytes();
  check_raw_frames_fit(options, spec.episode_steps, available, kRawFillHeadroomBytes);

  const int k = options.action_repeat;
  const int distinct = args.frames > 0 ? args.frames : spec.episode_steps + 1;
  Stopwatch render_watch;
  const std::vector<std::vector<std::uint8_t>> rendered = render_episode_frames(*env, distinct, args.seed);
  const double render_s = render_watch.seconds();
  const std::vector<AgentStep> episode = build_episode(spec, k, options.store_skipped_frames, rendered, args.seed);
  TimeStep first;
  first.pixels = rendered[0];

  ReplayStore store(options);
  const bool has_d2 = store.has_d2();
  auto full = [&] {
    return store.d1_size() == store.d1_capacity() && (!has_d2 || store.d2_size() == store.d2_capacity());
  };
  Stopwatch fill_watch, progress_watch;
  std::int64_t agent_steps = 0;
  while (!full()) {
    store.begin_episode(first);
    for (const AgentStep& step : episode) {
      store.add_agent_step(step);
      if (++agent_steps % 4096 == 0) {
        const std::int64_t left = available_memory_bytes();
        if (left >= 0 && left < kMinAvailableDuringFillBytes) {
          usage_error("bench buffer: stopped after {} env steps with {:.2f} GiB of memory left: the store does not fit "
                      "this machine with --compress {} (try zstd, or lower --d1 / --d2)",
                      store.env_steps_added(), static_cast<double>(left) / (1 << 30), args.compression);
        }
        if (!args.json && progress_watch.seconds() > 10.0) {
          fmt::print(stderr, "  filling: {} env steps, D1 {}/{}, D2 {}/{}, {:.2f} GiB\n", store.env_steps_added(),
                     store.d1_size(), store.d1_capacity(), store.d2_size(), store.d2_capacity(),
                     static_cast<double>(store.memory().total_bytes()) / (1 << 30));
          progress_watch.restart();
        }
      }
      if (full()) break;
    }
  }
  const double fill_s = fill_watch.seconds();
  const ReplayMemory memory = store.memory();
  const std::int64_t peak_rss = peak_rss_bytes();  // before the naive buffer is allocated

  std::mt19937_64 generator(args.seed);
  TransitionBatch d1_batch, d2_batch;
  const int batch_size = args.batch_size;
  const SampleTiming d1_timing = time_batches(args.batches, [&] { store.sample_d1(batch_size, generator, d1_batch); });
  SampleTiming d2_timing;
  if (has_d2) d2_timing = time_batches(args.batches, [&] { store.sample_d2(batch_size, generator, d2_batch); });

  // The naive layout, filled with the same frames' stacks.
  const std::size_t frame_bytes = options.frame_bytes();
  const std::size_t stack_bytes = frame_bytes * options.frame_stack;
  SampleTiming naive_timing;
  {
    NaiveStackReplay naive(args.naive_capacity, stack_bytes);
    std::vector<std::uint8_t> obs(stack_bytes), next_obs(stack_bytes);
    const int n = static_cast<int>(rendered.size());
    for (int i = 0; i < args.naive_capacity; ++i) {
      for (int j = 0; j < options.frame_stack; ++j) {
        std::memcpy(obs.data() + j * frame_bytes, rendered[(i + j * k) % n].data(), frame_bytes);
        std::memcpy(next_obs.data() + j * frame_bytes, rendered[(i + (j + 1) * k) % n].data(), frame_bytes);
      }
      naive.set(i, obs.data(), next_obs.data());
    }
    std::vector<std::uint8_t> batch_obs, batch_next;
    naive_timing = time_batches(args.batches, [&] { naive.sample(batch_size, generator, batch_obs, batch_next); });
  }
  // Per transition: two stacks, action, reward, not_done (float32 each, as the reference stores them).
  const std::int64_t naive_bytes_per_transition =
      static_cast<std::int64_t>(2 * stack_bytes + sizeof(float) * (spec.action_dim + 2));
  const std::int64_t naive_projected_bytes = naive_bytes_per_transition * (store.d1_capacity() + store.d2_capacity());

  const std::int64_t held = std::max<std::int64_t>(1, store.held_env_steps());
  nlohmann::ordered_json report;
  report["benchmark"] = "buffer";
  report["commit"] = git_commit();
  report["hardware_threads"] = std::thread::hardware_concurrency();
  report["task"] = args.task;
  report["action_repeat"] = k;
  report["frame_stack"] = options.frame_stack;
  report["render_size"] = args.render_size;
  report["compression"] = to_string(options.compression);
  report["reference_interval"] = options.reference_interval;
  report["store_skipped_frames"] = options.store_skipped_frames;
  report["d1_capacity"] = store.d1_capacity();
  report["d2_capacity"] = store.d2_capacity();
  report["batch_size"] = batch_size;
  report["distinct_frames"] = distinct;
  report["render_s"] = render_s;
  report["d1_size"] = store.d1_size();
  report["d2_size"] = store.d2_size();
  report["env_steps_added"] = store.env_steps_added();
  report["env_steps_held"] = held;
  report["frames_held"] = memory.frames;
  report["raw_frame_bytes"] = memory.frames * static_cast<std::int64_t>(frame_bytes);
  report["frame_payload_bytes"] = memory.frame_payload_bytes;
  report["compression_ratio"] = static_cast<double>(memory.frames * static_cast<std::int64_t>(frame_bytes)) /
                                static_cast<double>(std::max<std::int64_t>(1, memory.frame_payload_bytes));
  report["store_bytes"] = memory.total_bytes();
  report["bytes_per_env_step"] = static_cast<double>(memory.total_bytes()) / static_cast<double>(held);
  report["peak_rss_bytes"] = peak_rss;
  report["fill_s"] = fill_s;
  report["fill_env_steps_per_s"] = static_cast<double>(store.env_steps_added()) / fill_s;
  nlohmann::ordered_json sample_ms;
  sample_ms["d1"] = d1_timing.mean_ms;
  sample_ms["d2"] = has_d2 ? nlohmann::ordered_json(d2_timing.mean_ms) : nlohmann::ordered_json(nullptr);
  sample_ms["naive"] = naive_timing.mean_ms;
  report["sample_ms"] = sample_ms;
  nlohmann::ordered_json median_ms;
  median_ms["d1"] = d1_timing.median_ms;
  median_ms["d2"] = has_d2 ? nlohmann::ordered_json(d2_timing.median_ms) : nlohmann::ordered_json(nullptr);
  median_ms["naive"] = naive_timing.median_ms;
  report["sample_ms_median"] = median_ms;
  nlohmann::ordered_json cpu_ms;
  cpu_ms["d1"] = d1_timing.cpu_ms;
  cpu_ms["d2"] = has_d2 ? nlohmann::ordered_json(d2_timing.cpu_ms) : nlohmann::ordered_json(nullptr);
  cpu_ms["naive"] = naive_timing.cpu_ms;
  report["sample_cpu_ms"] = cpu_ms;
  report["load_average_1m"] = load_average_1min();
  report["sample_batches"] = args.batches;
  report["naive_capacity"] = args.naive_capacity;
  report["naive_bytes_per_transition"] = naive_bytes_per_transition;
  report["naive_projected_bytes"] = naive_projected_bytes;
  return report;
}

void print_report(const nlohmann::ordered_json& r) {
  const double gib = 1 << 30;
  fmt::print("{} K={} F={} {}x{} compression {} (reference every {}), {}\n", r["task"].get<std::string>(),
             r["action_repeat"].get<int>(), r["frame_stack"].get<int>(), r["render_size"].get<int>(),
             r["render_size"].get<int>(), r["compression"].get<std::string>(), r["reference_interval"].get<int>(),
             r["store_skipped_frames"].get<bool>() ? "all frames" : "decision frames only");
  fmt::print("  D1 {} / {}   D2 {} / {}   frames {}   env steps held {}\n", r["d1_size"].get<std::int64_t>(),
             r["d1_capacity"].get<std::int64_t>(), r["d2_size"].get<std::int64_t>(),
             r["d2_capacity"].get<std::int64_t>(),
             r["frames_held"].get<std::int64_t>(), r["env_steps_held"].get<std::int64_t>());
  fmt::print("  store {:.2f} GiB ({:.0f} bytes/env step; raw frames {:.2f} GiB, {:.1f}x)   peak RSS {:.2f} GiB\n",
             r["store_bytes"].get<double>() / gib, r["bytes_per_env_step"].get<double>(),
             r["raw_frame_bytes"].get<double>() / gib, r["compression_ratio"].get<double>(),
             r["peak_rss_bytes"].get<double>() / gib);
  fmt::print("  fill {:.0f} env steps/s ({:.1f} s)\n", r["fill_env_steps_per_s"].get<double>(),
             r["fill_s"].get<double>());
  const auto& ms = r["sample_ms"];
  const auto& cpu = r["sample_cpu_ms"];
  auto d2_text = [](const nlohmann::ordered_json& value) {
    return value.is_null() ? std::string("(absent)") : fmt::format("{:.2f} ms", value.get<double>());
  };
  fmt::print("  sample {} from D1 {:.2f} ms, from D2 {}, naive stacks {:.2f} ms (wall; load average {:.1f})\n",
             r["batch_size"].get<int>(), ms["d1"].get<double>(), d2_text(ms["d2"]), ms["naive"].get<double>(),
             r["load_average_1m"].get<double>());
  fmt::print("  sample {} from D1 {:.2f} ms, from D2 {}, naive stacks {:.2f} ms (CPU time)\n",
             r["batch_size"].get<int>(), cpu["d1"].get<double>(), d2_text(cpu["d2"]), cpu["naive"].get<double>());
  fmt::print("  the naive layout would hold these capacities in {:.1f} GiB\n",
             r["naive_projected_bytes"].get<double>() / gib);
}

}  // namespace

void add_bench_buffer_command(CLI::App& bench) {
  CLI::App* command = bench.add_subcommand("buffer", "Replay store memory, fill rate and sampling cost on real frames");
  auto args = std::make_shared<BenchBufferArgs>();
  command->add_option("--task", args->task, "Task name (see `skipframe tasks`)")->required();
  command->add_option("--k", args->k, "Action repeat K (default: the task's)")->check(CLI::Range(1, 1000));
  command->add_option("--d1", args->d1, "D1 capacity, in transitions")->capture_default_str()
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{1000000000}));
  command->add_option("--d2", args->d2, "D2 capacity, in transitions (default: (K-1) * 100000)")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{1000000000}));
  command->add_option("--render-size", args->render_size, "Frame height and width")->capture_default_str()
      ->check(CLI::Range(1, 4096));
  command->add_option("--compress", args->compression, "Frame compression: none, lz4 or zstd")->capture_default_str();
  command->add_option("--reference-interval", args->reference_interval,
                      "Frames per reference group of compressed frames (0: each frame on its own)")
      ->capture_default_str();
  command->add_flag("--decisions-only", args->decisions_only, "Store decision frames only (no D2), as plain SAC does");
  command->add_option("--frames", args->frames, "Distinct frames to render and cycle (default: one whole episode)")
      ->check(CLI::Range(1, 100000));
  command->add_option("--batch-size", args->batch_size, "Transitions per sampled batch")->capture_default_str();
  command->add_option("--batches", args->batches, "Batches timed per buffer")->capture_default_str();
  command->add_option("--naive-capacity", args->naive_capacity, "Transitions in the naive comparison buffer")
      ->capture_default_str();
  command->add_option("--seed", args->seed, "Seed of the rendered episode and of sampling")->capture_default_str();
  command->add_flag("--json", args->json, "Print one JSON object");
  command->add_option("--out", args->out, "Also write the JSON to this file");
  command->callback([args] {
    const nlohmann::ordered_json report = run_bench(*args);
    if (!args->out.empty()) write_file_atomically(args->out, report.dump(2) + "\n");
    if (args->json) {
      fmt::print("{}\n", report.dump());
    } else {
      print_report(report);
    }
  });
}

}  // namespace skipframe
