// ActionRepeat returns every intermediate frame, reward and state of an agent step.
#include "envs/action_repeat.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/util/errors.h"
#include "envs/dmc_env.h"

namespace skipframe {
namespace {

EnvOptions pixel_options(int size = 32) {
  EnvOptions options;
  options.observation_kind = ObservationKind::Pixels;
  options.image_height = options.image_width = size;
  return options;
}

TEST(ActionRepeat, ReturnsAllKFramesRewardsAndStatesOfPlainStepping) {
  auto repeated_env = make_env("cartpole-swingup", EnvOptions{});
  auto plain_env = make_env("cartpole-swingup", EnvOptions{});
  ActionRepeat repeat(*repeated_env, 4);
  repeat.reset(3);
  plain_env->reset(3);
  const std::vector<double> action{0.7};
  const AgentStep step = repeat.step(action);
  ASSERT_EQ(step.frames.size(), 4u);
  EXPECT_EQ(step.action, action);
  double reward_sum = 0.0;
  for (const TimeStep& frame : step.frames) {
    const TimeStep expected = plain_env->step(action);
    EXPECT_EQ(frame.state, expected.state);
    EXPECT_EQ(frame.reward, expected.reward);
    reward_sum += expected.reward;
  }
  EXPECT_DOUBLE_EQ(step.reward, reward_sum);
  EXPECT_FALSE(step.last);
}

TEST(ActionRepeat, RendersEveryFrameOrOnlyTheDecisionFrame) {
  auto env = make_env("cartpole-swingup", pixel_options());
  ActionRepeat repeat(*env, 3);
  repeat.reset(0);
  const AgentStep all = repeat.step({0.5}, FrameRendering::All);
  for (const TimeStep& frame : all.frames) EXPECT_EQ(frame.pixels.size(), 3u * 32 * 32);
  const AgentStep last_only = repeat.step({0.5}, FrameRendering::LastOnly);
  EXPECT_TRUE(last_only.frames[0].pixels.empty());
  EXPECT_TRUE(last_only.frames[1].pixels.empty());
  EXPECT_EQ(last_only.frames[2].pixels.size(), 3u * 32 * 32);
}

TEST(ActionRepeat, EpisodeEndsCleanlyWhenTheTimeLimitFallsInsideARepeat) {
  // 1000 = 333 * 3 + 1: the final agent step has a single frame.
  auto env = make_env("cartpole-swingup", pixel_options(16));
  ActionRepeat repeat(*env, 3);
  EXPECT_EQ(repeat.agent_steps_per_episode(), 334);
  repeat.reset(0);
  int agent_steps = 0, env_steps = 0;
  AgentStep step;
  do {
    step = repeat.step({0.0}, FrameRendering::LastOnly);
    ++agent_steps;
    env_steps += static_cast<int>(step.frames.size());
  } while (!step.last);
  EXPECT_EQ(agent_steps, 334);
  EXPECT_EQ(env_steps, 1000);
  EXPECT_EQ(step.frames.size(), 1u);
  EXPECT_TRUE(step.final_frame().last());
  EXPECT_EQ(step.final_frame().pixels.size(), 3u * 16 * 16);  // the final frame is always rendered
  EXPECT_THROW(repeat.step({0.0}), UsageError);                // no stepping past the end
  repeat.reset();
  EXPECT_NO_THROW(repeat.step({0.0}));
}

TEST(ActionRepeat, RefusesNonFiniteAndWronglyShapedActions) {
  auto env = make_env("cartpole-swingup", EnvOptions{});
  ActionRepeat repeat(*env, 2);
  repeat.reset(0);
  EXPECT_THROW(repeat.step({std::nan("")}), UsageError);
  EXPECT_THROW(repeat.step({std::numeric_limits<double>::infinity()}), UsageError);
  EXPECT_THROW(repeat.step({0.1, 0.2}), UsageError);
  EXPECT_THROW(repeat.step({}), UsageError);
  EXPECT_NO_THROW(repeat.step({0.1}));
}

TEST(ActionRepeat, RefusesRepeatsOutsideTheEpisode) {
  auto env = make_env("cartpole-swingup", EnvOptions{});
  EXPECT_THROW(ActionRepeat(*env, 0), UsageError);
  EXPECT_THROW(ActionRepeat(*env, 1001), UsageError);
  EXPECT_NO_THROW(ActionRepeat(*env, 1000));
}

}  // namespace
}  // namespace skipframe
