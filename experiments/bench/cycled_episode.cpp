#include "experiments/bench/cycled_episode.h"

#include <algorithm>

#include "core/util/random_state.h"
#include "envs/random_actions.h"

namespace skipframe {

std::vector<std::vector<std::uint8_t>> render_episode_frames(DmcEnv& env, int frames, std::uint32_t seed) {
  RandomState random(seed);
  std::vector<std::vector<std::uint8_t>> out;
  TimeStep time_step = env.reset(seed);
  out.push_back(time_step.pixels);
  while (static_cast<int>(out.size()) < frames) {
    time_step = time_step.last() ? env.reset() : env.step(uniform_random_action(env.spec(), random));
    out.push_back(time_step.pixels);
  }
  return out;
}

// One episode's agent steps over the cycled frames: env step e shows rendered[e % n].
std::vector<AgentStep> build_episode(const EnvSpec& spec, int k, bool with_skipped_pixels,
                                     const std::vector<std::vector<std::uint8_t>>& rendered, std::uint32_t seed) {
  RandomState random(seed + 1);
  std::vector<AgentStep> steps;
  const int n = static_cast<int>(rendered.size());
  for (int t = 0; t < spec.episode_steps; t += k) {
    AgentStep step;
    step.action = uniform_random_action(spec, random);
    const int end = std::min(t + k, spec.episode_steps);
    for (int e = t + 1; e <= end; ++e) {
      TimeStep frame;
      frame.type = e == spec.episode_steps ? StepType::Last : StepType::Mid;
      frame.reward = 0.5;
      if (with_skipped_pixels || e == end) frame.pixels = rendered[e % n];
      step.reward += frame.reward;
      step.frames.push_back(std::move(frame));
    }
    step.last = end == spec.episode_steps;
    steps.push_back(std::move(step));
  }
  return steps;
}

}  // namespace skipframe
