#include "core/trainer/evaluator.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>

#include "buffers/observation_stacker.h"

namespace skipframe {

std::uint32_t evaluation_seed(std::int64_t run_seed) {
  constexpr std::uint32_t kOffset = 100000;
  return static_cast<std::uint32_t>(run_seed) + kOffset;
}

std::unique_ptr<VideoWriter> open_evaluation_video(const std::filesystem::path& path, const EnvSpec& spec,
                                                   int render_size, int action_repeat, const VideoEncoder& encoder) {
  const int width = spec.image_width > 0 ? spec.image_width : render_size;
  const int height = spec.image_height > 0 ? spec.image_height : render_size;
  return std::make_unique<VideoWriter>(path, width, height, 1.0 / (spec.control_timestep * action_repeat), encoder);
}

EvaluationResult evaluate(Agent& agent, Env& env, int action_repeat, int frame_stack, int episodes,
                          std::uint32_t seed, const FrameRecorder& record) {
  ActionRepeat repeat(env, action_repeat);
  ObservationStacker stacker(env.spec(), frame_stack);
  std::vector<double> returns;
  returns.reserve(episodes);
  std::vector<std::uint8_t> rendered;
  const auto record_frame = [&](const TimeStep& time_step) {
    if (time_step.pixels.empty()) {
      rendered = env.render();  // state observations: render from the env's camera
      record(rendered.data());
    } else {
      record(time_step.pixels.data());
    }
  };
  for (int episode = 0; episode < episodes; ++episode) {
    const bool recording = episode == 0 && record;
    const TimeStep first = episode == 0 ? repeat.reset(seed) : repeat.reset();
    if (recording) record_frame(first);
    stacker.reset(first);
    double episode_return = 0.0;
    bool last = false;
    while (!last) {
      const AgentStep step = repeat.step(agent.act(stacker.observation(), ActMode::Mean), FrameRendering::LastOnly);
      episode_return += step.reward;
      last = step.last;
      if (recording) record_frame(step.final_frame());
      if (!last) stacker.push(step.final_frame());
    }
    returns.push_back(episode_return);
  }
  EvaluationResult result;
  result.episodes = episodes;
  if (returns.empty()) {
    // No episode: no return, rather than a 0 that reads like one.
    result.return_mean = result.return_std = result.return_min = result.return_max = std::nan("");
    return result;
  }
  result.return_mean = std::accumulate(returns.begin(), returns.end(), 0.0) / returns.size();
  double squares = 0.0;
  for (double r : returns) squares += (r - result.return_mean) * (r - result.return_mean);
  result.return_std = std::sqrt(squares / returns.size());
  const auto [low, high] = std::minmax_element(returns.begin(), returns.end());
  result.return_min = *low;
  result.return_max = *high;
  result.returns = std::move(returns);
  return result;
}

}  // namespace skipframe
