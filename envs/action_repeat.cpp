#include "envs/action_repeat.h"

#include "core/util/errors.h"

namespace skipframe {

ActionRepeat::ActionRepeat(Env& env, int repeat) : env_(env), repeat_(repeat) {
  if (repeat < 1 || repeat > env.spec().episode_steps) {
    usage_error("action_repeat = {} is out of range: it must be in 1..{} (the episode length of {})", repeat,
                env.spec().episode_steps, env.spec().task);
  }
}

int ActionRepeat::agent_steps_per_episode() const {
  return (env_.spec().episode_steps + repeat_ - 1) / repeat_;
}

AgentStep ActionRepeat::step(const std::vector<double>& action, FrameRendering rendering) {
  AgentStep result;
  result.action = action;
  result.frames.reserve(repeat_);
  for (int i = 0; i < repeat_; ++i) {
    const bool final_of_repeat = i == repeat_ - 1;
    // Whether this is the final frame is known only after stepping when the time limit falls
    // inside the repeat; render it then if it was skipped.
    TimeStep frame = env_.step(action, rendering == FrameRendering::All || final_of_repeat);
    if (frame.last() && !final_of_repeat && rendering == FrameRendering::LastOnly &&
        env_.spec().observation_kind == ObservationKind::Pixels) {
      frame.pixels = env_.render();
    }
    result.reward += frame.reward;
    result.last = frame.last();
    result.frames.push_back(std::move(frame));
    if (result.last) break;
  }
  return result;
}

}  // namespace skipframe
