// `skipframe probe --run DIR [--samples N] [--pixel-samples P] [--seed S | --as-of-env-step E]
// [--no-best] [--scale samples|d2] [--json]`: the pseudo-action probe
// (core/trainer/pseudo_action_probe.h) on a run's newest checkpoint: its agent's IDM, the window average, the best constant, the held action and a random
// one, each replayed on the simulator against the recorded skipped-frame transitions, with each
// candidate's mean, median and worst sample. --as-of-env-step probes again what the trainer probed
// at an earlier evaluation (the D2 transitions held then, the same draws), from the checkpoint's
// store, to dissect a number in train.csv (and, like the trainer, leaves best out of a run trained with
// run.probe_best = false). --scale picks whose spread scales each coordinate (the run's
// run.probe_scale unless given): with --as-of-env-step and the other choice, the same draws are
// scored the other way beside what train.csv logged. Reads the run; writes nothing there.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <optional>

#include "agents/relabeler_registry.h"
#include "buffers/replay_store.h"
#include "core/errors.h"
#include "core/text_table.h"
#include "core/trainer/pseudo_action_probe.h"
#include "experiments/checkpoint_agent.h"
#include "experiments/commands.h"
#include "experiments/probe_report.h"

namespace skipframe {
namespace {

struct ProbeArgs {
  std::string run;
  int samples = 256;
  int pixel_samples = 32;
  std::uint64_t seed = 1;
  std::optional<std::int64_t> as_of_env_step;
  bool no_best = false;
  std::string scale;  // empty: the run's run.probe_scale
  bool json = false;
};

std::string error_text(const std::optional<double>& value) {
  return value ? fmt::format("{:.4g}", *value) : std::string("-");
}

// The trainer's probe at one env step, as the run's train.csv logged it.
struct LoggedProbe {
  std::int64_t d2_size = 0;                   // D2's size when it was taken
  std::map<std::string, double> state_error;  // per candidate it had
};

LoggedProbe logged_probe(const std::filesystem::path& run, std::int64_t env_step) {
  const ProbeRows rows = read_probe_rows(run);
  const auto found = rows.find(env_step);
  if (found == rows.end()) {
    std::string probed;
    for (const auto& row : rows) probed += fmt::format("{}{}", probed.empty() ? "" : ", ", row.first);
    usage_error("--as-of-env-step {}: {} logged no probe at that env step (its probes: {})", env_step,
                (run / "train.csv").string(), probed.empty() ? "none" : probed);
  }
  const std::map<std::string, double>& values = found->second;
  const auto d2_size = values.find("d2_size");
  if (d2_size == values.end() || std::isnan(d2_size->second)) {
    usage_error("--as-of-env-step {}: {} has no d2_size at that env step", env_step, (run / "train.csv").string());
  }
  LoggedProbe logged;
  logged.d2_size = static_cast<std::int64_t>(d2_size->second);
  for (const std::string& name : probe_candidate_names()) {
    const auto value = values.find(fmt::format("probe_{}_state_error", name));
    if (value != values.end() && !std::isnan(value->second)) logged.state_error[name] = value->second;
  }
  return logged;
}

std::string worst_text(const WorstSample& worst) {
  return fmt::format("env step {} (l = {}): {} off by {:.3g} (scale {:.3g})", worst.env_step, worst.offset,
                     worst.coordinate, worst.deviation, worst.scale);
}

void run_probe_command(const ProbeArgs& args) {
  const std::filesystem::path checkpoint = checkpoint_of_run(args.run, "probe");
  if (args.samples < 1) usage_error("--samples {} is out of range: it must be >= 1", args.samples);
  if (args.pixel_samples < 0) usage_error("--pixel-samples {} is out of range: it must be >= 0", args.pixel_samples);

  const CheckpointAgent loaded = load_checkpoint_agent(checkpoint);
  const TrainerSettings& settings = loaded.run.settings;
  DmcEnv& env = *loaded.env;
  const Method& method = loaded.method;
  ReplayStore store(trainer_replay_options(settings, env.spec(), method.relabeler->uses_skipped_frames()));
  store.load(checkpoint / "replay.bin");

  ProbeOptions options;
  options.samples = args.samples;
  options.pixel_samples = args.pixel_samples;
  options.seed = args.seed;
  options.include_best = !args.no_best;
  const ProbeScale logged_scale = parse_probe_scale(settings.probe_scale, "the run's run.probe_scale");
  options.scale = args.scale.empty() ? logged_scale : parse_probe_scale(args.scale, "--scale");
  std::optional<LoggedProbe> logged;
  if (args.as_of_env_step) {
    const std::int64_t at = *args.as_of_env_step;
    const std::int64_t checkpoint_steps = store.env_steps_added();
    if (at < 0 || at > checkpoint_steps) {
      usage_error("--as-of-env-step {} is out of range: the checkpoint is at env step {}", at, checkpoint_steps);
    }
    logged = logged_probe(args.run, at);
    // D2 drops its oldest transitions only once full; until then its oldest N are what it held at N.
    if (at < checkpoint_steps && store.d2_size() >= store.d2_capacity()) {
      usage_error("--as-of-env-step {}: D2 is full ({} transitions), so some it held at env step {} may have left it "
                  "by the checkpoint's env step {}",
                  at, store.d2_size(), at, checkpoint_steps);
    }
    if (logged->d2_size > store.d2_size()) {
      usage_error("--as-of-env-step {}: train.csv says D2 held {} transitions then, the checkpoint holds {}", at,
                  logged->d2_size, store.d2_size());
    }
    options.samples = settings.probe_samples;
    options.pixel_samples = settings.probe_pixel_samples;
    options.seed = in_training_probe_seed(settings.seed, at);
    options.d2_oldest = logged->d2_size;
    // A run trained with run.probe_best = false logged no best, so there is nothing to reproduce.
    options.include_best = options.include_best && settings.probe_best;
    // The IDM is the checkpoint's: the one the trainer asked only when the checkpoint is that step's.
    options.include_idm = at == checkpoint_steps;
  }
  ProbeResult result = probe_pseudo_actions(store, env, *method.agent, options);
  if (args.as_of_env_step) result.env_steps = *args.as_of_env_step;

  if (args.json) {
    nlohmann::json json = probe_json(result);
    if (logged) {
      json["as_of_env_step"] = *args.as_of_env_step;
      json["logged_state_error"] = logged->state_error;
      json["logged_scale"] = probe_scale_name(logged_scale);
    }
    json["run"] = args.run;
    json["task"] = settings.task;
    json["method"] = settings.method;
    json["obs"] = settings.obs;
    json["seed"] = settings.seed;
    fmt::print("{}\n", json.dump(2));
    return;
  }
  fmt::print("{} {} {} seed {}, {} env step {}: {} skipped-frame transitions (K = {}), {} rendered; scales: the {}\n",
             settings.task, settings.method, settings.obs, settings.seed,
             logged ? "as the trainer probed it at" : "checkpoint at", result.env_steps, result.samples,
             result.action_repeat, result.pixel_samples,
             result.scale == ProbeScale::D2 ? "spread over every D2 transition drawn from" : "samples' spread");
  std::vector<std::string> header = {"candidate", "state_error", "median", "pixel_error", "worst", "worst sample"};
  if (logged) {
    // Scored another way than the trainer scored it, train.csv's column is named by its scale.
    header.insert(header.begin() + 2, result.scale == logged_scale
                                          ? std::string("train.csv")
                                          : fmt::format("train.csv ({})", probe_scale_name(logged_scale)));
  }
  std::vector<std::vector<std::string>> rows;
  for (const std::string& name : probe_candidate_names()) {
    const auto found = result.candidates.find(name);
    std::vector<std::string> row;
    if (found == result.candidates.end()) {
      const bool idm_left_out = name == "idm" && logged && logged->state_error.count("idm") > 0;
      const char* best_why = args.no_best ? "(--no-best)" : "(run.probe_best = false)";
      const char* why = name == "best" ? best_why : idm_left_out ? "(not this step's IDM)" : "(no IDM)";
      row = {name, why, "-", "-", "-", "-"};
    } else {
      const CandidateError& error = found->second;
      row = {name,
             fmt::format("{:.4g}", error.state_error),
             fmt::format("{:.4g}", error.median_state_error),
             error_text(error.pixel_error),
             fmt::format("{:.4g}", error.worst.state_error),
             worst_text(error.worst)};
    }
    if (logged) {
      const auto value = logged->state_error.find(name);
      row.insert(row.begin() + 2, value == logged->state_error.end() ? "-" : fmt::format("{:.4g}", value->second));
    }
    rows.push_back(row);
  }
  std::vector<ColumnAlign> align(header.size(), ColumnAlign::Right);
  align.front() = ColumnAlign::Left;
  align.back() = ColumnAlign::Left;
  fmt::print("{}", format_table(header, rows, align, TableStyle::Plain));
}

}  // namespace

void add_probe_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "probe", "Replay a run's skipped-frame transitions on the simulator with each candidate pseudo-action");
  auto args = std::make_shared<ProbeArgs>();
  command->add_option("--run", args->run, "Run directory with a checkpoint")->required();
  command->add_option("--samples", args->samples, "Skipped-frame transitions to replay")->capture_default_str();
  command->add_option("--pixel-samples", args->pixel_samples, "Of those, how many to render (pixel runs)")
      ->capture_default_str();
  CLI::Option* seed = command->add_option("--seed", args->seed, "Seed of the probe's draws")->capture_default_str();
  CLI::Option* samples = command->get_option("--samples");
  CLI::Option* pixel_samples = command->get_option("--pixel-samples");
  command
      ->add_option("--as-of-env-step", args->as_of_env_step,
                   "Probe again what the trainer probed at this evaluation (its samples, draws and D2 of then)")
      ->excludes(seed)
      ->excludes(samples)
      ->excludes(pixel_samples);
  command->add_flag("--no-best", args->no_best,
                   "Leave out the best constant's search (most of the probe's time; the others are unchanged)");
  command
      ->add_option("--scale", args->scale,
                   "Each coordinate's scale: the probed samples' spread (samples) or every D2 transition's (d2); "
                   "default: the run's run.probe_scale")
      ->check(CLI::IsMember({"samples", "d2"}));
  command->add_flag("--json", args->json, "Print one JSON object");
  command->callback([args] { run_probe_command(*args); });
}

}  // namespace skipframe
