#pragma once
// ActionRepeat: one agent step = the same action applied for K control steps.
//
// Unlike the usual wrapper it throws nothing away: every intermediate frame, reward and state is
// returned, because skipframe trains on the skipped frames (docs/architecture.md, "ActionRepeat").
#include <vector>

#include "envs/env.h"

namespace skipframe {

// Which of the K frames of an agent step get rendered (pixel mode).
enum class FrameRendering {
  All,       // every env step: what the skipped-frame buffers store
  LastOnly,  // the decision frames only: plain action-repeat training and evaluation
};

struct AgentStep {
  std::vector<double> action;    // the action that was repeated
  std::vector<TimeStep> frames;  // one per env step, in order; size K, or fewer when the episode
                                 // hit its time limit inside the repeat
  double reward = 0.0;           // sum of the frames' rewards
  bool last = false;             // the episode ended during this agent step
  const TimeStep& final_frame() const { return frames.back(); }
};

class ActionRepeat {
 public:
  ActionRepeat(Env& env, int repeat);

  TimeStep reset(std::uint32_t seed) { return env_.reset(seed); }
  TimeStep reset() { return env_.reset(); }
  AgentStep step(const std::vector<double>& action, FrameRendering rendering = FrameRendering::All);

  int repeat() const { return repeat_; }
  Env& env() { return env_; }
  // Agent steps in a full episode: ceil(episode_steps / K).
  int agent_steps_per_episode() const;

 private:
  Env& env_;
  int repeat_;
};

}  // namespace skipframe
