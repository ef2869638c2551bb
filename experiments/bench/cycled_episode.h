#pragma once
// Replay fills for benchmarks: a few hundred real frames rendered once and cycled through whole
// episodes, so that a store can be filled to capacity at memory speed instead of render speed.
// `bench buffer` and `bench update` fill their stores this way.
#include <cstdint>
#include <vector>

#include "envs/action_repeat.h"
#include "envs/dmc_env.h"

namespace skipframe {

// `frames` consecutive frames of random-policy episodes of `env` (a pixel env), from `seed`.
std::vector<std::vector<std::uint8_t>> render_episode_frames(DmcEnv& env, int frames, std::uint32_t seed);

// One episode's agent steps at action repeat k over the cycled frames: env step e shows
// rendered[e % n]; every per-env-step reward is 0.5; actions are uniformly random. Without
// `with_skipped_pixels` only each agent step's last frame carries pixels (what a store that keeps
// no skipped frames is fed).
std::vector<AgentStep> build_episode(const EnvSpec& spec, int k, bool with_skipped_pixels,
                                     const std::vector<std::vector<std::uint8_t>>& rendered, std::uint32_t seed);

}  // namespace skipframe
