#pragma once
// Evaluation: episodes on a separate environment instance with the deterministic (mean) action,
// rendering decision frames only.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <vector>

#include "agents/api/agent.h"
#include "core/util/video_writer.h"
#include "envs/action_repeat.h"

namespace skipframe {

struct EvaluationResult {
  int episodes = 0;
  double return_mean = 0.0;
  double return_std = 0.0;  // population std over episodes
  double return_min = 0.0;
  double return_max = 0.0;
  std::vector<double> returns;  // each episode's, in order
};

// The env seed of a run's evaluations: apart from its training env's (the run's seed), and the
// same at every evaluation, so `skipframe eval` on a checkpoint replays the run's own evaluation.
std::uint32_t evaluation_seed(std::int64_t run_seed);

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

// A video of what `evaluate` records: decision frames at the rate the agent decides, the size of
// the env's frames (state observations have none in the spec: env.render_size, `render_size`).
std::unique_ptr<VideoWriter> open_evaluation_video(const std::filesystem::path& path, const EnvSpec& spec,
                                                   int render_size, int action_repeat, const VideoEncoder& encoder);

}  // namespace skipframe
