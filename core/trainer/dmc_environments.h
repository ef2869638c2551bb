#pragma once
// The registry's tasks as a run's envs: the DmcEnv options a run's settings give, and the
// factories the trainer makes its envs with unless told otherwise.
#include "core/trainer/off_policy_trainer.h"
#include "envs/dmc_env.h"

namespace skipframe {

EnvOptions env_options_for(const TrainerSettings& settings);

TrainerEnvironments dmc_environments(const TrainerSettings& settings);

}  // namespace skipframe
