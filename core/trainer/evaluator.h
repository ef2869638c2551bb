#pragma once
// Evaluation: episodes on a separate environment instance with the deterministic (mean) action,
// rendering decision frames only.
#include <cstdint>

#include "agents/agent.h"
#include "envs/action_repeat.h"
#include "envs/dmc_env.h"

namespace skipframe {

struct EvaluationResult {
  int episodes = 0;
  double return_mean = 0.0;
  double return_std = 0.0;  // population std over episodes
  double return_min = 0.0;
  double return_max = 0.0;
};

// Runs `episodes` full episodes. The environment is reseeded with `seed` first, so every
// evaluation of a run starts from the same initial states (comparable over training, and
// independent of when the evaluation happens, which keeps resumed runs identical).
EvaluationResult evaluate(Agent& agent, Env& env, int action_repeat, int frame_stack, int episodes,
                          std::uint32_t seed);

}  // namespace skipframe
