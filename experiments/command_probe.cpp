// `skipframe probe --run DIR [--samples N] [--pixel-samples P] [--seed S] [--json]`: the
// pseudo-action probe (core/trainer/pseudo_action_probe.h) on a run's newest checkpoint: its
// agent's IDM, the window average, the held action and a random one, each replayed on the
// simulator against the recorded skipped-frame transitions. Reads the run; writes nothing there.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>

#include "agents/relabeler_registry.h"
#include "buffers/replay_store.h"
#include "core/errors.h"
#include "core/text_table.h"
#include "core/trainer/pseudo_action_probe.h"
#include "experiments/checkpoint_agent.h"
#include "experiments/commands.h"

namespace skipframe {
namespace {

struct ProbeArgs {
  std::string run;
  int samples = 256;
  int pixel_samples = 32;
  std::uint64_t seed = 1;
  bool json = false;
};

std::string error_text(const std::optional<double>& value) {
  return value ? fmt::format("{:.4g}", *value) : std::string("-");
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
  const ProbeResult result = probe_pseudo_actions(store, env, *method.agent, options);

  if (args.json) {
    nlohmann::json json = probe_json(result);
    json["run"] = args.run;
    json["task"] = settings.task;
    json["method"] = settings.method;
    json["obs"] = settings.obs;
    json["seed"] = settings.seed;
    fmt::print("{}\n", json.dump(2));
    return;
  }
  fmt::print("{} {} {} seed {}, checkpoint at env step {}: {} skipped-frame transitions (K = {}), {} rendered\n",
             settings.task, settings.method, settings.obs, settings.seed, result.env_steps, result.samples,
             result.action_repeat, result.pixel_samples);
  std::vector<std::vector<std::string>> rows;
  for (const std::string& name : probe_candidate_names()) {
    const auto found = result.candidates.find(name);
    if (found == result.candidates.end()) {
      rows.push_back({name, "(no IDM)", "-"});
      continue;
    }
    rows.push_back({name, fmt::format("{:.4g}", found->second.state_error), error_text(found->second.pixel_error)});
  }
  fmt::print("{}", format_table({"candidate", "state_error", "pixel_error"}, rows,
                                {ColumnAlign::Left, ColumnAlign::Right, ColumnAlign::Right}, TableStyle::Plain));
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
  command->add_option("--seed", args->seed, "Seed of the probe's draws")->capture_default_str();
  command->add_flag("--json", args->json, "Print one JSON object");
  command->callback([args] { run_probe_command(*args); });
}

}  // namespace skipframe
