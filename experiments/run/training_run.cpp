#include "experiments/run/training_run.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <fmt/ranges.h>
#include <map>
#include <mutex>

#include "agents/api/agent_registry.h"
#include "agents/api/method.h"
#include "agents/api/relabeler_registry.h"
#include "agents/nn/torch_runtime.h"
#include "augment/augmentation_registry.h"
#include "core/trainer/dmc_environments.h"
#include "core/trainer/probe_hook.h"
#include "core/util/atomic_file.h"
#include "core/util/errors.h"
#include "core/util/text_file.h"
#include "core/util/nearest_name.h"
#include "core/trainer/checkpoint.h"
#include "core/util/video_writer.h"

namespace skipframe {

MethodSpec method_spec_for(const TrainerSettings& settings) {
  MethodSpec spec = find_method(settings.method);
  if (!settings.agent.empty()) spec.agent = settings.agent;
  if (!settings.augmentation.empty()) spec.augmentation = settings.augmentation;
  if (!settings.relabeler.empty()) spec.relabeler = settings.relabeler;
  spec.extra_updates = settings.extra_updates;
  return spec;
}

AgentContext agent_context_for(const TrainerSettings& settings, const EnvSpec& spec) {
  AgentContext context;
  context.kind = spec.observation_kind;
  context.channels = settings.frame_stack * (spec.observation_kind == ObservationKind::Pixels ? 3 : spec.state_dim);
  context.height = spec.image_height;
  context.width = spec.image_width;
  context.action_dim = spec.action_dim;
  context.device = settings.device;
  context.seed = static_cast<std::uint64_t>(settings.seed);
  return context;
}

namespace {

// One section's table with every key: the preset's values over the defaults its describer lists.
void write_section_defaults(const std::vector<SettingDescription>& descriptions, const std::string& section,
                            Config& config) {
  for (const SettingDescription& description : descriptions) {
    const std::string key = section + "." + description.key;
    if (config.contains(key)) continue;
    if (description.type == "int") config.set_int(key, std::stoll(description.default_value));
    else if (description.type == "float" && description.default_value != "auto")
      config.set_double(key, std::stod(description.default_value));
    else if (description.type == "bool") config.set_bool(key, description.default_value == "true");
    else config.set_string(key, description.default_value);
  }
}

// Refuses a key of `section` that `descriptions` (what `owner` accepts) does not list, before a run
// directory is touched, naming the nearest one.
void check_section_keys(const Config& config, const std::string& section, const std::vector<SettingDescription>& descriptions,
                        const std::string& owner) {
  std::vector<std::string> known;
  for (const SettingDescription& d : descriptions) known.push_back(d.key);
  for (const auto& [key, value] : section_settings(config, section)) {
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    const std::string hint = did_you_mean(key, known);
    if (known.empty()) usage_error("unknown setting '{}.{}': {} has no settings", section, key, owner);
    usage_error("unknown setting '{}.{}' for {}{} (its keys: {})", section, key, owner, hint, fmt::join(known, ", "));
  }
}

// The env spec a run's settings give, built once per (task, observation, frame size, quality):
// compiling a task's MJCF model costs tens of milliseconds, and listing or checking a preset
// prepares hundreds of runs over a handful of tasks.
EnvSpec env_spec_for(const TrainerSettings& settings) {
  static std::mutex mutex;
  static std::map<std::string, EnvSpec> specs;
  const std::string key = fmt::format("{}|{}|{}|{}", settings.task, settings.obs, settings.render_size,
                                      settings.render_quality);
  const std::lock_guard<std::mutex> lock(mutex);
  auto found = specs.find(key);
  if (found == specs.end()) found = specs.emplace(key, make_env(settings.task, env_options_for(settings))->spec()).first;
  return found->second;
}

}  // namespace

PreparedRun prepare_run(const Config& config) {
  PreparedRun run;
  run.config = config;
  TrainerSettings settings = trainer_settings_from(config);
  const EnvSpec env_spec = env_spec_for(settings);
  settings = resolve_trainer_settings(settings, env_spec, find_method(settings.method).extra_updates);
  const MethodSpec spec = method_spec_for(settings);
  // [method] records what the run was built from, not an empty "the method's own".
  settings.agent = spec.agent;
  settings.augmentation = spec.augmentation;
  settings.relabeler = spec.relabeler;
  const RelabelerNeeds needs = relabeler_needs(spec.relabeler);
  check_trainer_settings(settings, env_spec, needs.skipped_frames);
  // Unknown keys of the method's own tables are refused now, before a run directory is touched.
  const bool pixels = env_spec.observation_kind == ObservationKind::Pixels;
  check_section_keys(config, "agent", agent_settings(spec.agent), fmt::format("agent {}", spec.agent));
  check_section_keys(config, "relabeler", relabeler_settings(spec.relabeler), fmt::format("relabeler {}", spec.relabeler));
  const std::vector<SettingDescription> augmentation_keys =
      pixels ? augmentation_settings(spec.augmentation) : std::vector<SettingDescription>{};
  check_section_keys(config, "augment", augmentation_keys,
                     pixels ? fmt::format("augmentation {}", spec.augmentation)
                            : std::string("a state run (augmentations apply to pixels)"));
  if (settings.video) find_video_encoder();  // a missing ffmpeg is refused now, not at the first evaluation
  write_trainer_settings(settings, run.config);
  write_section_defaults(agent_settings(spec.agent), "agent", run.config);
  write_section_defaults(relabeler_settings(spec.relabeler), "relabeler", run.config);
  write_section_defaults(augmentation_keys, "augment", run.config);
  run.settings = settings;
  return run;
}

MethodSettings method_settings_for(const PreparedRun& run) {
  MethodSettings settings;
  settings.agent = section_settings(run.config, "agent");
  settings.relabeler = section_settings(run.config, "relabeler");
  settings.augmentation = section_settings(run.config, "augment");
  return settings;
}

Method build_method(const PreparedRun& run, const EnvSpec& spec) {
  return make_method(method_spec_for(run.settings), agent_context_for(run.settings, spec), method_settings_for(run));
}

TrainerOptions trainer_options_for(const PreparedRun& run) {
  TrainerOptions options;
  options.config_text = run.config.to_toml();
  options.environments = dmc_environments(run.settings);
  if (run.settings.probe_samples > 0) options.hooks.push_back(std::make_shared<ProbeHook>(options.environments->make_physics_replay));
  return options;
}

TrainingSummary execute_run(const PreparedRun& run, const std::filesystem::path& dir) {
  const TrainerSettings& settings = run.settings;
  apply_torch_runtime({settings.device, settings.threads});
  // The lock first: nothing is written into DIR by a process that does not hold it.
  const RunDirectoryLock lock(dir);
  if (std::filesystem::exists(dir / "config.toml")) {
    usage_error("{} already holds a run (its config.toml): another process began one there first", dir.string());
  }
  const auto env = make_env(settings.task, env_options_for(settings));
  Method method = build_method(run, env->spec());
  write_file_atomically(dir / "config.toml", run.config.to_toml());
  OffPolicyTrainer trainer(settings, *method.agent, *method.relabeler, dir, trainer_options_for(run));
  return trainer.run();
}

bool run_finished(const std::filesystem::path& dir, std::int64_t env_steps) {
  const std::filesystem::path file = dir / "summary.json";
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error) || std::filesystem::file_size(file, error) > (1 << 20)) return false;
  try {
    const nlohmann::json summary = nlohmann::json::parse(read_text_file(file));
    return summary.is_object() && summary.contains("env_steps") && summary["env_steps"].is_number_integer() &&
           (env_steps < 0 || summary["env_steps"].get<std::int64_t>() == env_steps);
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

TrainingSummary resume_run(const PreparedRun& run, const std::filesystem::path& dir) {
  const TrainerSettings& settings = run.settings;
  apply_torch_runtime({settings.device, settings.threads});
  const auto env = make_env(settings.task, env_options_for(settings));
  Method method = build_method(run, env->spec());
  const RunDirectoryLock lock(dir);
  TrainerOptions options = trainer_options_for(run);
  options.resolve_saved_config = [](const Config& saved) { return prepare_run(saved).config; };
  options.resume = has_checkpoint(dir);
  if (!options.resume) {
    fmt::print(stderr, "{} has no checkpoint yet: starting the run again from scratch\n", dir.string());
    remove_checkpoint_temporaries(dir);
    for (const char* name : {"eval.csv", "train.csv", "timing.csv", "videos"}) std::filesystem::remove_all(dir / name);
  }
  OffPolicyTrainer trainer(settings, *method.agent, *method.relabeler, dir, options);
  return trainer.run();
}

}  // namespace skipframe
