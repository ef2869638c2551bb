// Properties every registered task must have: a consistent spec, exact episode length, seeding
// that reproduces and differs, and sane pixels.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>

#include "envs/dmc_env.h"
#include "envs/random_actions.h"
#include "envs/task_registry.h"

namespace skipframe {
namespace {

class EveryTask : public ::testing::TestWithParam<std::string> {};

EnvOptions pixels(int size) {
  EnvOptions options;
  options.observation_kind = ObservationKind::Pixels;
  options.image_height = options.image_width = size;
  return options;
}

// Random-action rollout of `steps` control steps; returns the concatenated states and rewards.
std::vector<double> rollout(DmcEnv& env, std::uint32_t seed, int steps) {
  RandomState actions(seed + 1000);
  std::vector<double> trace = env.reset(seed).state;
  for (int i = 0; i < steps; ++i) {
    const TimeStep step = env.step(uniform_random_action(env.spec(), actions));
    trace.insert(trace.end(), step.state.begin(), step.state.end());
    trace.push_back(step.reward);
  }
  return trace;
}

TEST_P(EveryTask, SpecIsConsistent) {
  const auto env = make_env(GetParam(), EnvOptions{});
  const EnvSpec& spec = env->spec();
  EXPECT_EQ(spec.task, GetParam());
  EXPECT_GT(spec.state_dim, 0);
  EXPECT_GT(spec.action_dim, 0);
  ASSERT_EQ(spec.action_low.size(), static_cast<std::size_t>(spec.action_dim));
  ASSERT_EQ(spec.action_high.size(), static_cast<std::size_t>(spec.action_dim));
  for (int i = 0; i < spec.action_dim; ++i) EXPECT_LT(spec.action_low[i], spec.action_high[i]);
  EXPECT_GE(spec.n_sub_steps, 1);
  EXPECT_DOUBLE_EQ(spec.control_timestep, spec.physics_timestep * spec.n_sub_steps);
  EXPECT_GE(spec.default_action_repeat, 1);
  EXPECT_EQ(spec.episode_steps % 1, 0);
  EXPECT_FALSE(spec.camera.empty());
  const TimeStep first = env->reset(0);
  EXPECT_TRUE(first.first());
  EXPECT_EQ(first.state.size(), static_cast<std::size_t>(spec.state_dim));
  EXPECT_TRUE(first.pixels.empty());  // state mode renders nothing
}

TEST_P(EveryTask, EpisodeLastsExactlyItsStepsWithDiscountOne) {
  const auto env = make_env(GetParam(), EnvOptions{});
  const EnvSpec& spec = env->spec();
  RandomState actions(5);
  TimeStep step = env->reset(1);
  int steps = 0;
  while (!step.last()) {
    step = env->step(uniform_random_action(spec, actions));
    ++steps;
    ASSERT_EQ(step.discount, 1.0);
    ASSERT_TRUE(std::isfinite(step.reward));
    ASSERT_GE(step.reward, 0.0);
    ASSERT_LE(step.reward, 1.0);
    ASSERT_LE(steps, spec.episode_steps);
  }
  EXPECT_EQ(steps, spec.episode_steps);
}

TEST_P(EveryTask, SameSeedReproducesStatesAndRewards) {
  const auto a = make_env(GetParam(), EnvOptions{});
  const auto b = make_env(GetParam(), EnvOptions{});
  EXPECT_EQ(rollout(*a, 17, 50), rollout(*b, 17, 50));
  // A second episode from the same generator is reproduced too.
  const TimeStep second_a = a->reset();
  const TimeStep second_b = b->reset();
  EXPECT_EQ(second_a.state, second_b.state);
}

TEST_P(EveryTask, DifferentSeedsGiveDifferentStarts) {
  const auto env = make_env(GetParam(), EnvOptions{});
  std::set<std::vector<double>> starts;
  for (std::uint32_t seed = 0; seed < 5; ++seed) starts.insert(env->reset(seed).state);
  EXPECT_EQ(starts.size(), 5u);
  // Consecutive episodes of one generator differ as well.
  const std::vector<double> first = env->reset(3).state;
  EXPECT_NE(env->reset().state, first);
}

TEST_P(EveryTask, PixelsHaveTheRightSizeAndVary) {
  const auto env = make_env(GetParam(), pixels(48));
  const EnvSpec& spec = env->spec();
  EXPECT_EQ(spec.observation_shape(), (std::vector<int>{3, 48, 48}));
  const TimeStep first = env->reset(2);
  ASSERT_EQ(first.pixels.size(), 3u * 48 * 48);
  const auto [low, high] = std::minmax_element(first.pixels.begin(), first.pixels.end());
  EXPECT_GT(*high - *low, 30) << "frame is (nearly) constant";
  // A different state renders differently.
  const TimeStep other = env->reset(9);
  EXPECT_NE(first.pixels, other.pixels);
}

TEST_P(EveryTask, IdenticalStatesRenderIdenticalFrames) {
  const auto a = make_env(GetParam(), pixels(40));
  const auto b = make_env(GetParam(), pixels(40));
  RandomState actions_a(1), actions_b(1);
  a->reset(4);
  b->reset(4);
  for (int i = 0; i < 5; ++i) {
    const TimeStep step_a = a->step(uniform_random_action(a->spec(), actions_a));
    const TimeStep step_b = b->step(uniform_random_action(b->spec(), actions_b));
    ASSERT_EQ(step_a.pixels, step_b.pixels);
  }
  // Rendering the same state twice gives the same frame.
  EXPECT_EQ(a->render(), a->render());
}

TEST_P(EveryTask, SkippedRenderLeavesPixelsEmpty) {
  const auto env = make_env(GetParam(), pixels(24));
  env->reset(0);
  const TimeStep step = env->step(std::vector<double>(env->spec().action_dim, 0.0), false);
  EXPECT_TRUE(step.pixels.empty());
  EXPECT_EQ(step.state.size(), static_cast<std::size_t>(env->spec().state_dim));
}

// The pseudo-action probe and the oracle restore stored states on an env of their own, which never
// begins an episode, and replay actions on them: a stored state and its step's action must give
// that step's next stored state bit for bit, and its reward, at each of an episode's first 300
// steps (all of reach-duplo's 250, its free brick included, whose quaternion MuJoCo normalises in
// place). The model values an episode sets travel with the state (Task::episode_model: reacher's
// target, finger-spin's damping), so the last state also renders to the recorded frame.
TEST_P(EveryTask, EveryStoredStateReplaysItsStepBitForBit) {
  const auto env = make_env(GetParam(), pixels(32));
  const auto replay = make_env(GetParam(), pixels(32));
  RandomState actions(8);
  TimeStep step = env->reset(6);
  int replayed = 0, different = 0, different_rewards = 0, different_frames = 0;
  for (int i = 0; i < 300 && !step.last(); ++i) {
    const std::vector<double> start = step.physics;
    const std::vector<double> action = uniform_random_action(env->spec(), actions);
    // reacher's reward is 0 until the finger touches the target, which random actions may never
    // do; every 10th step's frame shows the target wherever it is.
    const bool render = i % 10 == 0;
    step = env->step(action, render);
    replay->restore_physics(start);
    replay->step_physics(action);
    std::vector<double> reached;
    replay->physics_state(reached);
    ++replayed;
    if (reached != step.physics) ++different;
    if (replay->physics_reward() != step.reward) ++different_rewards;
    if (render && replay->render() != step.pixels) ++different_frames;
  }
  EXPECT_GE(replayed, 100);
  EXPECT_EQ(different, 0) << "of " << replayed << " steps";
  EXPECT_EQ(different_rewards, 0) << "of " << replayed << " steps";
  EXPECT_EQ(different_frames, 0) << "of " << (replayed + 9) / 10 << " frames";
}

INSTANTIATE_TEST_SUITE_P(Suite, EveryTask, ::testing::ValuesIn(task_names()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param;
                           std::replace_if(name.begin(), name.end(), [](char c) { return !std::isalnum(c); }, '_');
                           return name;
                         });

// Mean brightness of the top and bottom quarters of a frame's rows.
std::pair<double, double> top_and_bottom_brightness(const std::vector<std::uint8_t>& chw, int size) {
  double top = 0.0, bottom = 0.0;
  const int band = size / 4;
  for (int c = 0; c < 3; ++c) {
    for (int row = 0; row < band; ++row) {
      for (int col = 0; col < size; ++col) {
        top += chw[(c * size + row) * size + col];
        bottom += chw[(c * size + size - 1 - row) * size + col];
      }
    }
  }
  return {top, bottom};
}

TEST(Pixels, SideCamerasShowTheSkyAboveTheFloor) {
  // The suite's sky is lighter than its checker floor, so an upright frame is brighter on top.
  // (walker's camera looks 30 degrees down: its lower quarter is lit floor, brighter than the sky,
  // so it is left out; the orientation itself comes from the shared renderer.)
  for (const std::string task : {"cartpole-swingup", "cheetah-run", "hopper-hop"}) {
    const std::vector<std::string> names = task_names();
    if (std::find(names.begin(), names.end(), task) == names.end()) continue;
    const auto env = make_env(task, pixels(64));
    const auto [top, bottom] = top_and_bottom_brightness(env->reset(0).pixels, 64);
    EXPECT_GT(top, bottom) << task << ": frame looks upside down";
  }
}

TEST(Pixels, CartpolePoleUprightAppearsAboveTheCart) {
  // The fixed camera looks horizontally at the cart's height: an upright pole fills rows above
  // the image centre, a hanging one rows below.
  const auto env = make_env("cartpole-swingup", pixels(64));
  Physics& physics = env->physics();
  auto pole_rows_above_centre = [&](double hinge) {
    env->reset(0);
    physics.joint_qpos("slider") = 0.0;
    physics.joint_qpos("hinge_1") = hinge;
    physics.forward_without_actuation();
    const std::vector<std::uint8_t> frame = env->render();
    // The 'self' material (.7 .5 .3) is the only strongly red-over-blue colour in the scene.
    int above = 0, below = 0;
    const int plane = 64 * 64;
    for (int row = 0; row < 64; ++row) {
      for (int col = 0; col < 64; ++col) {
        const int i = row * 64 + col;
        const bool pole_coloured = frame[i] > frame[2 * plane + i] + 60;
        if (pole_coloured && row < 26) ++above;
        if (pole_coloured && row > 38) ++below;
      }
    }
    return std::make_pair(above, below);
  };
  const auto [up_above, up_below] = pole_rows_above_centre(0.0);
  const auto [down_above, down_below] = pole_rows_above_centre(M_PI);
  EXPECT_GT(up_above, 10);
  EXPECT_LT(up_below, up_above);
  EXPECT_GT(down_below, 10);
  EXPECT_LT(down_above, down_below);
}

}  // namespace
}  // namespace skipframe
