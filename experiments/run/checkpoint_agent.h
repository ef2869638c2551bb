#pragma once
// The agent of a run's newest checkpoint, for the commands that read a run without training it
// (`probe`, `eval`): the run's resolved settings, an env like the run's, and its method with the
// saved weights. Nothing in the run directory is written.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "agents/api/method.h"
#include "envs/dmc_env.h"
#include "experiments/run/training_run.h"

namespace skipframe {

struct CheckpointAgent {
  std::int64_t env_step = 0;         // the env step its manifest records
  PreparedRun run;                   // from its config.toml
  std::unique_ptr<DmcEnv> env;       // built as the run's own
  Method method;                     // agent.pt loaded (the replay store is the caller's to load)
};

// `run_dir` is the value of --run; a missing directory or one without a checkpoint is a
// UsageError naming it ("the run has no checkpoint to <purpose>").
std::filesystem::path checkpoint_of_run(const std::string& run_dir, const std::string& purpose);

// Loads the checkpoint checkpoint_of_run found (LibTorch's threads set from the run's settings).
CheckpointAgent load_checkpoint_agent(const std::filesystem::path& checkpoint);

}  // namespace skipframe
