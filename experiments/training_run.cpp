#include "experiments/training_run.h"

#include <algorithm>

#include "agents/agent_registry.h"
#include "agents/method.h"
#include "agents/relabeler_registry.h"
#include "agents/torch_runtime.h"
#include "core/atomic_file.h"
#include "core/errors.h"

namespace skipframe {
namespace {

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

}  // namespace

PreparedRun prepare_run(const Config& config) {
  PreparedRun run;
  run.config = config;
  TrainerSettings settings = trainer_settings_from(config);
  const auto env = make_env(settings.task, env_options_for(settings));
  settings = resolve_trainer_settings(settings, env->spec(), find_method(settings.method).extra_updates);
  const MethodSpec spec = method_spec_for(settings);
  check_trainer_settings(settings, env->spec(), make_relabeler(spec.relabeler)->uses_skipped_frames());
  // Refuse unknown agent keys now, before a run directory is touched.
  const auto keys = agent_settings(spec.agent);
  for (const auto& [key, value] : section_settings(config, "agent")) {
    const bool known = std::any_of(keys.begin(), keys.end(), [&](const SettingDescription& d) { return d.key == key; });
    if (!known) usage_error("unknown agent setting 'agent.{}' for agent {}", key, spec.agent);
  }
  write_trainer_settings(settings, run.config);
  write_agent_settings(spec.agent, run.config);
  run.settings = settings;
  return run;
}

TrainingSummary execute_run(const PreparedRun& run, const std::filesystem::path& dir) {
  const TrainerSettings& settings = run.settings;
  apply_torch_runtime({settings.device, settings.threads});
  const auto env = make_env(settings.task, env_options_for(settings));
  Method method = make_method(method_spec_for(settings), agent_context_for(settings, env->spec()),
                              section_settings(run.config, "agent"));
  write_file_atomically(dir / "config.toml", run.config.to_toml());
  OffPolicyTrainer trainer(settings, *method.agent, *method.relabeler, dir);
  return trainer.run();
}

}  // namespace skipframe
