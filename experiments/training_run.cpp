#include "experiments/training_run.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <mutex>

#include "agents/agent_registry.h"
#include "agents/method.h"
#include "agents/relabeler_registry.h"
#include "agents/torch_runtime.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/trainer/checkpoint.h"
#include "core/video_writer.h"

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

// The agent's table with every key: the preset's values over the agent's defaults.
void write_agent_settings(const std::string& agent, Config& config) {
  for (const SettingDescription& description : agent_settings(agent)) {
    const std::string key = "agent." + description.key;
    if (config.contains(key)) continue;
    if (description.type == "int") config.set_int(key, std::stoll(description.default_value));
    else if (description.type == "float" && description.default_value != "auto")
      config.set_double(key, std::stod(description.default_value));
    else if (description.type == "bool") config.set_bool(key, description.default_value == "true");
    else config.set_string(key, description.default_value);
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
  check_trainer_settings(settings, env_spec, make_relabeler(spec.relabeler)->uses_skipped_frames());
  // Refuse unknown agent keys now, before a run directory is touched.
  const auto keys = agent_settings(spec.agent);
  for (const auto& [key, value] : section_settings(config, "agent")) {
    const bool known = std::any_of(keys.begin(), keys.end(), [&](const SettingDescription& d) { return d.key == key; });
    if (!known) usage_error("unknown agent setting 'agent.{}' for agent {}", key, spec.agent);
  }
  if (settings.video) find_video_encoder();  // a missing ffmpeg is refused now, not at the first evaluation
  write_trainer_settings(settings, run.config);
  write_agent_settings(spec.agent, run.config);
  run.settings = settings;
  return run;
}

Method build_method(const PreparedRun& run, const EnvSpec& spec) {
  return make_method(method_spec_for(run.settings), agent_context_for(run.settings, spec),
                     section_settings(run.config, "agent"));
}

TrainingSummary execute_run(const PreparedRun& run, const std::filesystem::path& dir) {
  const TrainerSettings& settings = run.settings;
  apply_torch_runtime({settings.device, settings.threads});
  const auto env = make_env(settings.task, env_options_for(settings));
  Method method = build_method(run, env->spec());
  write_file_atomically(dir / "config.toml", run.config.to_toml());
  const RunDirectoryLock lock(dir);
  TrainerOptions options;
  options.config_text = run.config.to_toml();
  OffPolicyTrainer trainer(settings, *method.agent, *method.relabeler, dir, options);
  return trainer.run();
}

TrainingSummary resume_run(const PreparedRun& run, const std::filesystem::path& dir) {
  const TrainerSettings& settings = run.settings;
  apply_torch_runtime({settings.device, settings.threads});
  const auto env = make_env(settings.task, env_options_for(settings));
  Method method = build_method(run, env->spec());
  const RunDirectoryLock lock(dir);
  TrainerOptions options;
  options.config_text = run.config.to_toml();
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
