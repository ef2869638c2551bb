// `skipframe probe --run DIR [--samples N] [--pixel-samples P] [--seed S | --as-of-env-step E |
// --every-evaluation] [--no-best] [--scale samples|d2] [--json]`: the pseudo-action probe
// (core/trainer/pseudo_action_probe.h) on a run's newest checkpoint: its agent's IDM, the window average, the best constant, the held action and a random
// one, each replayed on the simulator against the recorded skipped-frame transitions, with each
// candidate's mean, median and worst sample. --as-of-env-step probes again what the trainer probed
// at an earlier evaluation (the D2 transitions held then, the same draws), from the checkpoint's
// store, to dissect a number in train.csv (and, like the trainer, leaves best out of a run trained with
// run.probe_best = false); --every-evaluation does so for every evaluation train.csv logged, loading
// the checkpoint once. --scale picks whose spread scales each coordinate (the run's
// run.probe_scale unless given): with --as-of-env-step and the other choice, the same draws are
// scored the other way beside what train.csv logged. An older reacher-easy state run, whose stored
// states lack the target, is probed with the target each frame's observation reveals
// (docs/probe.md). Reads the run; writes nothing there.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <optional>

#include "agents/api/relabeler_registry.h"
#include "buffers/replay_store.h"
#include "core/util/env_step_text.h"
#include "core/util/errors.h"
#include "core/util/text_table.h"
#include "core/trainer/pseudo_action_probe.h"
#include "experiments/run/checkpoint_agent.h"
#include "experiments/cli/commands.h"
#include "experiments/report/probe_report.h"

namespace skipframe {
namespace {

struct ProbeArgs {
  std::string run;
  int samples = 256;
  int pixel_samples = 32;
  std::uint64_t seed = 1;
  std::optional<std::int64_t> as_of_env_step;
  std::string as_of_env_step_text;  // as typed: 50000, 50k, 5e4
  bool every_evaluation = false;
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
  std::int64_t d1_size = 0;                   // and D1's (0: not logged)
  std::map<std::string, double> state_error;  // per candidate it had
};

// `what` names the option in errors ("--as-of-env-step 300").
LoggedProbe logged_probe(const ProbeRows& rows, const std::filesystem::path& run, std::int64_t env_step,
                         const std::string& what) {
  const auto found = rows.find(env_step);
  if (found == rows.end()) {
    std::string probed;
    for (const auto& row : rows) probed += fmt::format("{}{}", probed.empty() ? "" : ", ", row.first);
    usage_error("{}: {} logged no probe at that env step (its probes: {})", what, (run / "train.csv").string(),
                probed.empty() ? "none" : probed);
  }
  const std::map<std::string, double>& values = found->second;
  const auto d2_size = values.find("d2_size");
  if (d2_size == values.end() || std::isnan(d2_size->second)) {
    usage_error("{}: {} has no d2_size at env step {}", what, (run / "train.csv").string(), env_step);
  }
  LoggedProbe logged;
  logged.d2_size = static_cast<std::int64_t>(d2_size->second);
  const auto d1_size = values.find("d1_size");
  if (d1_size != values.end() && !std::isnan(d1_size->second)) logged.d1_size = static_cast<std::int64_t>(d1_size->second);
  for (const std::string& name : probe_candidate_names()) {
    const auto value = values.find(fmt::format("probe_{}_state_error", name));
    if (value != values.end() && !std::isnan(value->second)) logged.state_error[name] = value->second;
  }
  return logged;
}

// An evaluation after the checkpoint's env step is not in its store.
void check_reached_by_checkpoint(const ReplayStore& store, std::int64_t at, const std::string& what) {
  if (at < 0 || at > store.env_steps_added()) {
    usage_error("{} is out of range: the checkpoint is at env step {}", what, store.env_steps_added());
  }
}

// The options that draw what the trainer drew at env step `at` (its samples, seed and the D2 it
// held then), refused where the checkpoint's store can no longer give that back. The caller has
// already checked that the checkpoint reached `at`.
ProbeOptions as_of_options(ProbeOptions options, const TrainerSettings& settings, const ReplayStore& store,
                           const LoggedProbe& logged, std::int64_t at, const std::string& what) {
  const std::int64_t checkpoint_steps = store.env_steps_added();
  // D2 drops its oldest transitions only once full; until then its oldest N are what it held at N.
  if (at < checkpoint_steps && store.d2_size() >= store.d2_capacity()) {
    usage_error("{}: D2 is full ({} transitions), so some it held at env step {} may have left it by the "
                "checkpoint's env step {}",
                what, store.d2_size(), at, checkpoint_steps);
  }
  if (logged.d2_size > store.d2_size()) {
    usage_error("{}: train.csv says D2 held {} transitions then, the checkpoint holds {}", what, logged.d2_size,
                store.d2_size());
  }
  options.samples = settings.probe_samples;
  options.pixel_samples = settings.probe_pixel_samples;
  options.seed = in_training_probe_seed(settings.seed, at);
  options.d2_oldest = logged.d2_size;
  // The d1 view drew from the D1 held then: its oldest that many while D1 has not been full.
  const bool d1_kept = logged.d1_size > 0 && logged.d1_size <= store.d1_size() &&
                       (at == checkpoint_steps || store.d1_size() < store.d1_capacity());
  options.d1_oldest = d1_kept ? logged.d1_size : 0;
  options.include_d1 = options.include_d1 && d1_kept;
  // A run trained with run.probe_best = false logged no best, so there is nothing to reproduce.
  options.include_best = options.include_best && settings.probe_best;
  // The IDM is the checkpoint's: the one the trainer asked only when the checkpoint is that step's.
  options.include_trained_labels = at == checkpoint_steps;
  // And so is the policy: its distance from that step's labels would be today's policy's.
  options.include_policy_distance = options.include_policy_distance && at == checkpoint_steps;
  return options;
}

std::string worst_text(const WorstSample& worst) {
  return fmt::format("env step {} (l = {}): {} off by {:.3g} (scale {:.3g})", worst.env_step, worst.offset,
                     worst.coordinate, worst.deviation, worst.scale);
}

std::string scale_text(ProbeScale scale) {
  return scale == ProbeScale::D2 ? "spread over every D2 transition drawn from" : "samples' spread";
}

// How an older run's stored states were completed (load_probe_store).
enum class StoreCompletion { None, Revealed, EnvValues };

// Loads the checkpoint's store. A run saved before its task kept the episode's model values with the
// simulator state (reacher-easy's target) is completed where those values do not enter the dynamics:
// with the values each frame's observation reveals (to float32 precision), else with this env's own,
// which leaves its states replaying exactly and its rewards and observations not.
StoreCompletion load_probe_store(ReplayStore& store, const std::filesystem::path& file, DmcEnv& env) {
  const EnvSpec& spec = env.spec();
  if (spec.episode_model_dim == 0 || spec.episode_model_in_dynamics ||
      spec.observation_kind != ObservationKind::States) {
    store.load(file);
    return StoreCompletion::None;
  }
  bool every_one_revealed = true;
  const bool completed = store.load_completing_physics(
      file, spec.episode_model_dim, [&](const std::vector<double>& observation, std::vector<double>& state) {
        every_one_revealed = env.complete_physics_state(state, observation) && every_one_revealed;
      });
  if (!completed) return StoreCompletion::None;
  if (every_one_revealed) {
    spdlog::warn("{} keeps {}'s simulator states without the {} model values each episode sets (an older binary "
                 "saved it); each is completed with the values its frame's observation reveals, to float32 precision",
                 file.string(), spec.task, spec.episode_model_dim);
    return StoreCompletion::Revealed;
  }
  spdlog::warn("{} keeps {}'s simulator states without the {} model values each episode sets (an older binary "
               "saved it); they do not enter this task's dynamics, so the state errors are exact, but the replayed "
               "rewards and observations are not the episode's: reward_error and the held windows are left out (null)",
               file.string(), spec.task, spec.episode_model_dim);
  return StoreCompletion::EnvValues;
}

void add_run_fields(nlohmann::json& json, const ProbeArgs& args, const TrainerSettings& settings) {
  json["run"] = args.run;
  json["task"] = settings.task;
  json["method"] = settings.method;
  json["obs"] = settings.obs;
  json["seed"] = settings.seed;
}

nlohmann::json as_of_json(const ProbeResult& result, std::int64_t at, const LoggedProbe& logged,
                          ProbeScale logged_scale) {
  nlohmann::json json = probe_json(result);
  json["as_of_env_step"] = at;
  json["logged_state_error"] = logged.state_error;
  json["logged_scale"] = probe_scale_name(logged_scale);
  return json;
}

// --every-evaluation: each evaluation train.csv logged a probe at, probed again from the one
// checkpoint, a row each; a cell is the replayed mean beside the logged one.
void print_every_evaluation(const ProbeArgs& args, const TrainerSettings& settings, ReplayStore& store,
                            DmcEnv& env, const Method& method, const ProbeOptions& base, ProbeScale logged_scale) {
  const ProbeRows rows = read_probe_rows(args.run);
  if (rows.empty()) {
    usage_error("--every-evaluation: {} logged no probe (run.probe_samples = {})",
                (std::filesystem::path(args.run) / "train.csv").string(), settings.probe_samples);
  }
  // Every step is checked before any is probed, so a refusal comes at once rather than after minutes.
  std::vector<std::pair<std::int64_t, LoggedProbe>> evaluations;
  std::vector<ProbeOptions> options;
  for (const auto& row : rows) {
    const std::string what = fmt::format("--every-evaluation (env step {})", row.first);
    check_reached_by_checkpoint(store, row.first, what);
    evaluations.emplace_back(row.first, logged_probe(rows, args.run, row.first, what));
    options.push_back(as_of_options(base, settings, store, evaluations.back().second, row.first, what));
  }
  nlohmann::json json_rows = nlohmann::json::array();
  std::vector<std::vector<std::string>> table_rows;
  for (std::size_t i = 0; i < evaluations.size(); ++i) {
    const auto& [at, logged] = evaluations[i];
    ProbeResult result = probe_pseudo_actions(store, env, *method.agent, options[i]);
    result.env_steps = at;
    if (args.json) {
      json_rows.push_back(as_of_json(result, at, logged, logged_scale));
      continue;
    }
    std::vector<std::string> cells = {std::to_string(at), std::to_string(logged.d2_size)};
    for (const std::string& name : probe_candidate_names()) {
      const auto found = result.candidates.find(name);
      const auto value = logged.state_error.find(name);
      const std::string replayed = found == result.candidates.end() ? "-" : fmt::format("{:.4g}", found->second.state_error);
      const std::string logged_text = value == logged.state_error.end() ? "-" : fmt::format("{:.4g}", value->second);
      cells.push_back(replayed + " / " + logged_text);
    }
    table_rows.push_back(cells);
  }
  if (args.json) {
    nlohmann::json json;
    add_run_fields(json, args, settings);
    json["scale"] = probe_scale_name(base.scale);
    json["logged_scale"] = probe_scale_name(logged_scale);
    json["evaluations"] = json_rows;
    fmt::print("{}\n", json.dump(2));
    return;
  }
  fmt::print("{} {} {} seed {}: the trainer's probe at each of {} evaluations, again from the checkpoint ({} "
             "skipped-frame transitions each, K = {}); scales: the {}; each cell: this probe's mean / train.csv's "
             "({}){}\n",
             settings.task, settings.method, settings.obs, settings.seed, evaluations.size(), settings.probe_samples,
             store.options().action_repeat,
             scale_text(base.scale), probe_scale_name(logged_scale),
             evaluations.size() > 1 ? "; the IDM only at the checkpoint's step, whose IDM it is" : "");
  std::vector<std::string> header = {"env step", "d2_size"};
  for (const std::string& name : probe_candidate_names()) header.push_back(name);
  std::vector<ColumnAlign> align(header.size(), ColumnAlign::Right);
  fmt::print("{}", format_table(header, table_rows, align, TableStyle::Plain));
}

void run_probe_command(const ProbeArgs& args) {
  const std::filesystem::path checkpoint = checkpoint_of_run(args.run, "probe");
  if (args.samples < 1) usage_error("--samples {} is out of range: it must be >= 1", args.samples);
  if (args.pixel_samples < 0) usage_error("--pixel-samples {} is out of range: it must be >= 0", args.pixel_samples);

  const CheckpointAgent loaded = load_checkpoint_agent(checkpoint);
  const TrainerSettings& settings = loaded.run.settings;
  DmcEnv& env = *loaded.env;
  const Method& method = loaded.method;
  ReplayStore store(trainer_replay_options(settings, env.spec(), method.relabeler->needs()));
  const StoreCompletion completion = load_probe_store(store, checkpoint / "replay.bin", env);

  ProbeOptions options;
  options.samples = args.samples;
  options.pixel_samples = args.pixel_samples;
  options.seed = args.seed;
  options.include_best = !args.no_best;
  options.episode_model_stored = completion != StoreCompletion::EnvValues;
  const ProbeScale logged_scale = parse_probe_scale(settings.probe_scale, "the run's run.probe_scale");
  options.scale = args.scale.empty() ? logged_scale : parse_probe_scale(args.scale, "--scale");
  if (args.every_evaluation) {
    print_every_evaluation(args, settings, store, env, method, options, logged_scale);
    return;
  }
  std::optional<LoggedProbe> logged;
  if (args.as_of_env_step) {
    const std::int64_t at = *args.as_of_env_step;
    const std::string what = fmt::format("--as-of-env-step {}", at);
    check_reached_by_checkpoint(store, at, what);  // before train.csv is read: the likelier mistake
    logged = logged_probe(read_probe_rows(args.run), args.run, at, what);
    options = as_of_options(options, settings, store, *logged, at, what);
  }
  ProbeResult result = probe_pseudo_actions(store, env, *method.agent, options);
  if (args.as_of_env_step) result.env_steps = *args.as_of_env_step;

  if (args.json) {
    nlohmann::json json = logged ? as_of_json(result, *args.as_of_env_step, *logged, logged_scale) : probe_json(result);
    add_run_fields(json, args, settings);
    fmt::print("{}\n", json.dump(2));
    return;
  }
  fmt::print("{} {} {} seed {}, {} env step {}: {} skipped-frame transitions (K = {}), {} rendered; scales: the {}\n",
             settings.task, settings.method, settings.obs, settings.seed,
             logged ? "as the trainer probed it at" : "checkpoint at", result.env_steps, result.samples,
             result.action_repeat, result.pixel_samples, scale_text(result.scale));
  std::vector<std::string> header = {"candidate", "state_error", "median", "pixel_error", "from policy", "worst",
                                     "worst sample"};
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
      const char* why = name == "best" ? best_why : idm_left_out ? "(not this step's IDM)" : "(not in this run)";
      row = {name, why, "-", "-", "-", "-", "-"};
    } else {
      const CandidateError& error = found->second;
      row = {name,
             fmt::format("{:.4g}", error.state_error),
             fmt::format("{:.4g}", error.median_state_error),
             error_text(error.pixel_error),
             error_text(error.policy_distance),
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
  fmt::print("from policy: the candidate's action against the policy's mean action at the transition's start, root mean "
             "square over action dimensions (- for the recorded sequence, which switches action)\n");
  for (const auto& [name, label] : result.transfer) {
    fmt::print("{} from D1 to D2 (states in D2's scale): on D1 {:.4g} from the recorded action's end state, on D2 {:.4g} "
               "from best's (whose own error, {:.4g}, bounds the floor from above); its action {:.4g} from the recorded one on D1, "
               "{:.4g} from best's on D2\n",
               name, label.d1_state_error, label.d2_state_from_best, result.candidates.at("best").state_error,
               label.d1_action_error, label.d2_action_from_best);
    if (label.held_state_error) {
      fmt::print("{} on held windows (each D2 start, its first action held K steps; constant, and never trained on): "
                 "{:.4g} from the held end state, its action {:.4g} from the held one\n",
                 name, *label.held_state_error, *label.held_action_error);
    }
  }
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
      ->add_option("--as-of-env-step", args->as_of_env_step_text,
                   "Probe again what the trainer probed at this evaluation (its samples, draws and D2 of then); "
                   "50000, 50k or 5e4")
      ->excludes(seed)
      ->excludes(samples)
      ->excludes(pixel_samples);
  command
      ->add_flag("--every-evaluation", args->every_evaluation,
                 "Probe again what the trainer probed at every evaluation train.csv logged, a row each")
      ->excludes("--as-of-env-step")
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
  command->callback([args] {
    if (!args->as_of_env_step_text.empty()) {
      args->as_of_env_step = parse_env_step(args->as_of_env_step_text, "--as-of-env-step");
    }
    run_probe_command(*args);
  });
}

}  // namespace skipframe
