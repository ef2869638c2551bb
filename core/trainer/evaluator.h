#pragma once
// Evaluation: episodes on a separate environment instance with the deterministic (mean) action,
// rendering decision frames only.
#include <cstdint>
#include <functional>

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
//
// With `record`, the first episode's decision frames go to it (the reset frame, then the final
// frame of every agent step: what the agent sees, no extra render in pixel mode), rendered from
// the env's camera in state mode. Rendering never changes the episode: the returns are the same
// with or without it.
using FrameRecorder = std::function<void(const std::uint8_t* chw)>;
EvaluationResult evaluate(Agent& agent, Env& env, int action_repeat, int frame_stack, int episodes,
                          std::uint32_t seed, const FrameRecorder& record = {});

}  // namespace skipframe
