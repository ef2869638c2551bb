#include "experiments/run/checkpoint_agent.h"

#include <optional>

#include "agents/nn/torch_runtime.h"
#include "core/util/config.h"
#include "core/util/errors.h"
#include "core/trainer/checkpoint.h"
#include "core/trainer/dmc_environments.h"

namespace skipframe {

namespace fs = std::filesystem;

fs::path checkpoint_of_run(const std::string& run_dir, const std::string& purpose) {
  if (!fs::is_directory(run_dir)) usage_error("--run {}: no such directory", run_dir);
  const std::optional<fs::path> checkpoint = find_checkpoint(run_dir);
  if (!checkpoint) {
    usage_error("--run {}: the run has no checkpoint to {} (one is written every run.checkpoint_every env steps "
                "and at the end)",
                run_dir, purpose);
  }
  return *checkpoint;
}

CheckpointAgent load_checkpoint_agent(const fs::path& checkpoint) {
  CheckpointAgent loaded;
  loaded.env_step = read_checkpoint_manifest(checkpoint).value("env_step", std::int64_t{0});
  loaded.run = prepare_run(Config::load_file(checkpoint / "config.toml"));
  const TrainerSettings& settings = loaded.run.settings;
  apply_torch_runtime({settings.device, settings.threads});
  loaded.env = make_env(settings.task, env_options_for(settings));
  loaded.method = build_method(loaded.run, loaded.env->spec());
  loaded.method.agent->load((checkpoint / "agent.pt").string());
  return loaded;
}

}  // namespace skipframe
