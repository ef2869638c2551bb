#pragma once
// Hand-made episodes with known content for the replay store tests, and an oracle that lists the
// transitions the definitions in buffers/replay_store.h call for, written from those definitions
// in env-step indices (not from the store's frame-id arithmetic).
//
// Frame (episode, e): its first bytes spell e and the episode, the rest is a background that
// depends on the episode plus a small object that moves with e (so that reference-frame
// compression has something to find and something to encode). States: (episode, e, e/4, -e).
// Physics value i: 1000 episode + e + i/4. Reward of env step e: e/2 + episode. Action at decision t: (t, episode). All exact in float32.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "buffers/replay_store.h"

namespace skipframe::testing {

inline ReplayOptions pixel_options(int k, int frame_stack = 3, int side = 4) {
  ReplayOptions options;
  options.observation_kind = ObservationKind::Pixels;
  options.frame_height = side;
  options.frame_width = side;
  options.action_dim = 2;
  options.action_repeat = k;
  options.frame_stack = frame_stack;
  options.d1_capacity = 1000;
  options.d2_capacity = 1000;
  return options;
}

inline ReplayOptions state_options(int k, int frame_stack = 1) {
  ReplayOptions options = pixel_options(k, frame_stack);
  options.observation_kind = ObservationKind::States;
  options.state_dim = 4;
  return options;
}

inline std::vector<std::uint8_t> frame_pixels(const ReplayOptions& options, int episode, int step) {
  std::vector<std::uint8_t> pixels(options.frame_bytes());
  const std::size_t n = pixels.size();
  for (std::size_t i = 0; i < n; ++i) pixels[i] = static_cast<std::uint8_t>(i / 16 + 3 * episode);
  if (n > 12) {
    const std::size_t object = 4 + (static_cast<std::size_t>(step) * 3) % (n - 12);
    for (std::size_t i = object; i < object + 8; ++i) pixels[i] = static_cast<std::uint8_t>(200 + step % 50);
  }
  pixels[0] = static_cast<std::uint8_t>(step & 0xff);
  pixels[1] = static_cast<std::uint8_t>(step >> 8);
  pixels[2] = static_cast<std::uint8_t>(episode & 0xff);
  pixels[3] = static_cast<std::uint8_t>(episode >> 8);
  return pixels;
}

inline std::vector<double> frame_state(int episode, int step) {
  return {static_cast<double>(episode), static_cast<double>(step), step / 4.0, -static_cast<double>(step)};
}

// Physics value i kept with frame (episode, e), when the store keeps physics states.
inline double physics_value(int episode, int step, int i) { return 1000.0 * episode + step + 0.25 * i; }

inline double step_reward(int episode, int step) { return step / 2.0 + episode; }

inline TimeStep make_time_step(const ReplayOptions& options, int episode, int step, bool with_pixels = true) {
  TimeStep time_step;
  time_step.type = step == 0 ? StepType::First : StepType::Mid;
  time_step.reward = step == 0 ? 0.0 : step_reward(episode, step);
  time_step.state = frame_state(episode, step);
  for (int i = 0; i < options.physics_state_dim; ++i) time_step.physics.push_back(physics_value(episode, step, i));
  if (options.observation_kind == ObservationKind::Pixels && with_pixels) {
    time_step.pixels = frame_pixels(options, episode, step);
  }
  return time_step;
}

// The agent step from decision t: frames t+1 .. min(t+K, T). In decision-only stores the
// intermediate frames come without pixels, as FrameRendering::LastOnly gives them.
inline AgentStep make_agent_step(const ReplayOptions& options, int episode, int t, int episode_steps) {
  AgentStep step;
  step.action = {static_cast<double>(t), static_cast<double>(episode)};
  const int end = std::min(t + options.action_repeat, episode_steps);
  for (int e = t + 1; e <= end; ++e) {
    const bool render = options.store_skipped_frames || e == end;
    step.frames.push_back(make_time_step(options, episode, e, render));
    step.reward += step.frames.back().reward;
  }
  step.last = end == episode_steps;
  if (step.last) step.frames.back().type = StepType::Last;
  return step;
}

inline void feed_episode(ReplayStore& store, int episode, int episode_steps) {
  const ReplayOptions& options = store.options();
  store.begin_episode(make_time_step(options, episode, 0));
  for (int t = 0; t < episode_steps; t += options.action_repeat) {
    store.add_agent_step(make_agent_step(options, episode, t, episode_steps));
  }
}

struct ExpectedTransition {
  int episode = 0;
  std::vector<int> obs_steps;   // env-step indices within the episode, oldest first
  std::vector<int> next_steps;
  double reward = 0.0;
  int first_action_step = 0;    // t (D1: the action taken)
  int second_action_step = -1;  // t + K (D2 only)
  float first_weight = 1.0f;
  std::int64_t env_step = 0;    // global env step of the obs's newest frame
};

inline std::vector<int> expected_stack(int u, int k, int frame_stack) {
  std::vector<int> steps;
  for (int j = frame_stack - 1; j >= 0; --j) steps.push_back(std::max(u - j * k, 0));
  return steps;
}

inline double expected_reward(int episode, int from, int to) {  // r_{from+1} + ... + r_{to}
  double sum = 0.0;
  for (int e = from + 1; e <= to; ++e) sum += step_reward(episode, e);
  return sum;
}

// D1 of one episode of T env steps whose reset frame is global env step `base`.
inline std::vector<ExpectedTransition> expected_d1(int episode, int episode_steps, int k, int frame_stack,
                                                   std::int64_t base) {
  std::vector<ExpectedTransition> out;
  for (int t = 0; t < episode_steps; t += k) {
    ExpectedTransition x;
    x.episode = episode;
    x.obs_steps = expected_stack(t, k, frame_stack);
    if (t + k <= episode_steps) {
      x.next_steps = expected_stack(t + k, k, frame_stack);
      x.reward = expected_reward(episode, t, t + k);
    } else {  // cut short by the time limit: o_T takes o_{t+K}'s place
      x.next_steps = std::vector<int>(x.obs_steps.begin() + 1, x.obs_steps.end());
      x.next_steps.push_back(episode_steps);
      x.reward = expected_reward(episode, t, episode_steps);
    }
    x.first_action_step = t;
    x.env_step = base + t;
    out.push_back(x);
  }
  return out;
}

inline std::vector<ExpectedTransition> expected_d2(int episode, int episode_steps, int k, int frame_stack,
                                                   std::int64_t base) {
  std::vector<ExpectedTransition> out;
  for (int t = 0; t + k < episode_steps; t += k) {  // a_{t+K} exists
    for (int l = 1; l < k; ++l) {
      const int u = t + l;
      if (u + k > episode_steps) break;
      ExpectedTransition x;
      x.episode = episode;
      x.obs_steps = expected_stack(u, k, frame_stack);
      x.next_steps = expected_stack(u + k, k, frame_stack);
      x.reward = expected_reward(episode, u, u + k);
      x.first_action_step = t;
      x.second_action_step = t + k;
      x.first_weight = static_cast<float>(k - l) / static_cast<float>(k);
      x.env_step = base + u;
      out.push_back(x);
    }
  }
  return out;
}

// Checks one frame of a batch row against the frame (episode, step), byte for byte.
inline void expect_frame(const ReplayOptions& options, const TransitionBatch& batch, bool next, int row, int j,
                         int episode, int step) {
  const std::size_t values = options.observation_kind == ObservationKind::Pixels
                                 ? options.frame_bytes()
                                 : static_cast<std::size_t>(options.state_dim);
  const std::size_t offset = (static_cast<std::size_t>(row) * options.frame_stack + j) * values;
  if (options.observation_kind == ObservationKind::Pixels) {
    const std::vector<std::uint8_t>& pixels = next ? batch.next_obs_pixels : batch.obs_pixels;
    const std::vector<std::uint8_t> expected = frame_pixels(options, episode, step);
    const std::vector<std::uint8_t> actual(pixels.begin() + offset, pixels.begin() + offset + values);
    EXPECT_EQ(actual[0] | actual[1] << 8, step) << (next ? "next_obs" : "obs") << " frame " << j;
    EXPECT_EQ(actual[2] | actual[3] << 8, episode) << (next ? "next_obs" : "obs") << " frame " << j;
    EXPECT_EQ(actual, expected) << "frame bytes of (" << episode << ", " << step << ")";
  } else {
    const std::vector<float>& states = next ? batch.next_obs_states : batch.obs_states;
    const std::vector<double> expected = frame_state(episode, step);
    for (std::size_t i = 0; i < values; ++i) {
      EXPECT_EQ(states[offset + i], static_cast<float>(expected[i])) << (next ? "next_obs" : "obs") << " frame " << j;
    }
  }
}

inline void expect_row(const ReplayOptions& options, const TransitionBatch& batch, int row, const ExpectedTransition& x,
                       bool skipped) {
  SCOPED_TRACE(::testing::Message() << "row " << row << ": episode " << x.episode << ", env step " << x.env_step);
  for (int j = 0; j < options.frame_stack; ++j) {
    expect_frame(options, batch, false, row, j, x.episode, x.obs_steps[j]);
    expect_frame(options, batch, true, row, j, x.episode, x.next_steps[j]);
  }
  EXPECT_EQ(batch.rewards[row], static_cast<float>(x.reward));
  EXPECT_EQ(batch.not_done[row], 1.0f);
  EXPECT_EQ(batch.env_steps[row], x.env_step);
  const int a = options.action_dim;
  if (skipped) {
    EXPECT_EQ(batch.window_first_actions[row * a], static_cast<float>(x.first_action_step));
    EXPECT_EQ(batch.window_first_actions[row * a + 1], static_cast<float>(x.episode));
    EXPECT_EQ(batch.window_second_actions[row * a], static_cast<float>(x.second_action_step));
    EXPECT_EQ(batch.window_second_actions[row * a + 1], static_cast<float>(x.episode));
    EXPECT_EQ(batch.window_first_weights[row], x.first_weight);
    EXPECT_TRUE(std::isnan(batch.actions[row * a]));
  } else {
    EXPECT_EQ(batch.actions[row * a], static_cast<float>(x.first_action_step));
    EXPECT_EQ(batch.actions[row * a + 1], static_cast<float>(x.episode));
  }
}

inline std::vector<std::int64_t> all_positions(std::int64_t size) {
  std::vector<std::int64_t> positions(static_cast<std::size_t>(size));
  for (std::int64_t i = 0; i < size; ++i) positions[static_cast<std::size_t>(i)] = i;
  return positions;
}

// Gathers a whole view and compares it with the expected transitions, in order.
inline void expect_view(ReplayStore& store, ReplayView view, const std::vector<ExpectedTransition>& expected) {
  const std::int64_t size = view == ReplayView::D1 ? store.d1_size() : store.d2_size();
  ASSERT_EQ(size, static_cast<std::int64_t>(expected.size())) << to_string(view) << " size";
  if (size == 0) return;
  TransitionBatch batch;
  store.gather(view, all_positions(size), batch);
  for (std::int64_t i = 0; i < size; ++i) {
    expect_row(store.options(), batch, static_cast<int>(i), expected[static_cast<std::size_t>(i)],
               view == ReplayView::D2);
  }
}

}  // namespace skipframe::testing
