// Index semantics of D1 and D2 on hand-made episodes whose frames spell their own env step:
// stacks and their spacing, the start-of-episode rule, reward sums, D2 windows and weights, the
// time limit inside an agent step, no crossing of episodes, for K = 1, 2, 4, 8.
#include <gtest/gtest.h>

#include "buffers/replay_store.h"
#include "replay_fixtures.h"

namespace skipframe {
namespace {

using testing::expect_view;
using testing::expected_d1;
using testing::expected_d2;
using testing::feed_episode;

// Reads back the (episode, env step) of frame j of a gathered pixel row.
int frame_step(const ReplayOptions& options, const std::vector<std::uint8_t>& pixels, int row, int j) {
  const std::size_t offset = (static_cast<std::size_t>(row) * options.frame_stack + j) * options.frame_bytes();
  return pixels[offset] | pixels[offset + 1] << 8;
}
int frame_episode(const ReplayOptions& options, const std::vector<std::uint8_t>& pixels, int row, int j) {
  const std::size_t offset = (static_cast<std::size_t>(row) * options.frame_stack + j) * options.frame_bytes();
  return pixels[offset + 2] | pixels[offset + 3] << 8;
}

TEST(ReplaySemantics, HandWrittenExampleAtK4) {
  // K = 4, F = 3, one 16-step episode: decisions at 0, 4, 8, 12.
  ReplayOptions options = testing::pixel_options(4);
  ReplayStore store(options);
  feed_episode(store, 0, 16);
  ASSERT_EQ(store.d1_size(), 4);
  ASSERT_EQ(store.d2_size(), 3 * 3);  // windows [0,4], [4,8], [8,12]; [12,16] has no a_16

  TransitionBatch d1;
  store.gather(ReplayView::D1, {0, 1, 2, 3}, d1);
  const std::vector<std::vector<int>> d1_obs = {{0, 0, 0}, {0, 0, 4}, {0, 4, 8}, {4, 8, 12}};
  const std::vector<std::vector<int>> d1_next = {{0, 0, 4}, {0, 4, 8}, {4, 8, 12}, {8, 12, 16}};
  for (int row = 0; row < 4; ++row) {
    for (int j = 0; j < 3; ++j) {
      EXPECT_EQ(frame_step(options, d1.obs_pixels, row, j), d1_obs[row][j]) << "D1 row " << row;
      EXPECT_EQ(frame_step(options, d1.next_obs_pixels, row, j), d1_next[row][j]) << "D1 row " << row;
    }
    // r_e = e / 2: r_{t+1} + ... + r_{t+4} = (4t + 10) / 2.
    const int t = 4 * row;
    EXPECT_EQ(d1.rewards[row], (4.0f * t + 10.0f) / 2.0f);
    EXPECT_EQ(d1.actions[row * 2], static_cast<float>(t));
  }

  TransitionBatch d2;
  store.gather(ReplayView::D2, testing::all_positions(9), d2);
  // Row 0 is u = 1: stack (0, 0, 1) -> (0, 1, 5), window (a_0, a_4) with weights 3/4, 1/4.
  EXPECT_EQ(frame_step(options, d2.obs_pixels, 0, 0), 0);
  EXPECT_EQ(frame_step(options, d2.obs_pixels, 0, 1), 0);
  EXPECT_EQ(frame_step(options, d2.obs_pixels, 0, 2), 1);
  EXPECT_EQ(frame_step(options, d2.next_obs_pixels, 0, 0), 0);
  EXPECT_EQ(frame_step(options, d2.next_obs_pixels, 0, 1), 1);
  EXPECT_EQ(frame_step(options, d2.next_obs_pixels, 0, 2), 5);
  EXPECT_EQ(d2.window_first_actions[0], 0.0f);
  EXPECT_EQ(d2.window_second_actions[0], 4.0f);
  EXPECT_EQ(d2.window_first_weights[0], 0.75f);
  EXPECT_EQ(d2.rewards[0], (2 + 3 + 4 + 5) / 2.0f);
  // Row 5 is u = 7 (window [4, 8], l = 3): stack (0, 3, 7) -> (3, 7, 11), weights 1/4, 3/4.
  EXPECT_EQ(frame_step(options, d2.obs_pixels, 5, 0), 0);
  EXPECT_EQ(frame_step(options, d2.obs_pixels, 5, 1), 3);
  EXPECT_EQ(frame_step(options, d2.obs_pixels, 5, 2), 7);
  EXPECT_EQ(frame_step(options, d2.next_obs_pixels, 5, 0), 3);
  EXPECT_EQ(frame_step(options, d2.next_obs_pixels, 5, 1), 7);
  EXPECT_EQ(frame_step(options, d2.next_obs_pixels, 5, 2), 11);
  EXPECT_EQ(d2.window_first_actions[5 * 2], 4.0f);
  EXPECT_EQ(d2.window_second_actions[5 * 2], 8.0f);
  EXPECT_EQ(d2.window_first_weights[5], 0.25f);
  EXPECT_EQ(d2.rewards[5], (8 + 9 + 10 + 11) / 2.0f);
  EXPECT_EQ(d2.env_steps[5], 7);
}

struct Layout {
  const char* name;
  ObservationKind kind;
  int frame_stack;
  bool store_skipped_frames;
};

const Layout kLayouts[] = {
    {"pixels F=3", ObservationKind::Pixels, 3, true},
    {"pixels F=1", ObservationKind::Pixels, 1, true},
    {"pixels F=3 decision frames only", ObservationKind::Pixels, 3, false},
    {"states F=1", ObservationKind::States, 1, true},
    {"states F=3", ObservationKind::States, 3, true},
    {"states F=3 decision frames only", ObservationKind::States, 3, false},
};

ReplayOptions options_for(const Layout& layout, int k) {
  ReplayOptions options = layout.kind == ObservationKind::Pixels ? testing::pixel_options(k, layout.frame_stack)
                                                                 : testing::state_options(k, layout.frame_stack);
  options.store_skipped_frames = layout.store_skipped_frames;
  return options;
}

TEST(ReplaySemantics, EveryTransitionMatchesTheDefinitionsForK1248) {
  for (const Layout& layout : kLayouts) {
    for (int k : {1, 2, 4, 8}) {
      // Whole agent steps, and a final step cut short after 1, K/2 and K-1 env steps.
      std::vector<int> remainders = {0};
      if (k > 1) remainders = {0, 1, k / 2, k - 1};
      for (int remainder : remainders) {
        const int episode_steps = 5 * k + remainder;
        SCOPED_TRACE(::testing::Message() << layout.name << ", K = " << k << ", T = " << episode_steps);
        ReplayStore store(options_for(layout, k));
        feed_episode(store, 3, episode_steps);
        expect_view(store, ReplayView::D1, expected_d1(3, episode_steps, k, layout.frame_stack, 0));
        if (store.has_d2()) {
          expect_view(store, ReplayView::D2, expected_d2(3, episode_steps, k, layout.frame_stack, 0));
        } else {
          EXPECT_EQ(store.d2_size(), 0);
          EXPECT_TRUE(k == 1 || !layout.store_skipped_frames);
        }
      }
    }
  }
}

TEST(ReplaySemantics, D2GetsNothingUntilTheSecondDecision) {
  const ReplayOptions options = testing::pixel_options(4);
  ReplayStore store(options);
  store.begin_episode(testing::make_time_step(options, 0, 0));
  EXPECT_EQ(store.d1_size(), 0);
  store.add_agent_step(testing::make_agent_step(options, 0, 0, 40));
  EXPECT_EQ(store.d1_size(), 1);  // D1 at t = 0 is complete with its agent step
  EXPECT_EQ(store.d2_size(), 0);  // D2 at 1..3 still wait for a_4
  store.add_agent_step(testing::make_agent_step(options, 0, 4, 40));
  EXPECT_EQ(store.d1_size(), 2);
  EXPECT_EQ(store.d2_size(), 3);
  store.add_agent_step(testing::make_agent_step(options, 0, 8, 40));
  EXPECT_EQ(store.d2_size(), 6);
}

TEST(ReplaySemantics, TimeLimitInsideTheFinalAgentStep) {
  // reach-duplo's 250-step episodes at K = 8: the final agent step has 2 env steps.
  const ReplayOptions options = testing::pixel_options(8);
  ReplayStore store(options);
  feed_episode(store, 0, 250);
  ASSERT_EQ(store.d1_size(), 32);  // t = 0, 8, ..., 248

  TransitionBatch d1;
  store.gather(ReplayView::D1, {31}, d1);
  EXPECT_EQ(frame_step(options, d1.obs_pixels, 0, 0), 232);
  EXPECT_EQ(frame_step(options, d1.obs_pixels, 0, 2), 248);
  EXPECT_EQ(frame_step(options, d1.next_obs_pixels, 0, 0), 240);
  EXPECT_EQ(frame_step(options, d1.next_obs_pixels, 0, 1), 248);
  EXPECT_EQ(frame_step(options, d1.next_obs_pixels, 0, 2), 250);  // o_T in place of o_256
  EXPECT_EQ(d1.rewards[0], (249 + 250) / 2.0f);                    // two rewards, not eight

  // Windows [0,8] .. [232,240] are whole (30 x 7); of [240,248] only u = 241, 242 fit before T;
  // [248,250] has no second action.
  EXPECT_EQ(store.d2_size(), 30 * 7 + 2);
  TransitionBatch d2;
  store.gather(ReplayView::D2, {store.d2_size() - 1}, d2);
  EXPECT_EQ(d2.env_steps[0], 242);
  EXPECT_EQ(frame_step(options, d2.next_obs_pixels, 0, 2), 250);
  EXPECT_EQ(d2.window_first_actions[0], 240.0f);
  EXPECT_EQ(d2.window_second_actions[0], 248.0f);
  EXPECT_EQ(d2.window_first_weights[0], 6.0f / 8.0f);
  EXPECT_FALSE(store.episode_open());
}

TEST(ReplaySemantics, NoTransitionCrossesAnEpisode) {
  for (int k : {2, 4, 8}) {
    SCOPED_TRACE(::testing::Message() << "K = " << k);
    const ReplayOptions options = testing::pixel_options(k);
    ReplayStore store(options);
    std::int64_t base = 0;
    std::vector<testing::ExpectedTransition> d1, d2;
    for (int episode = 0; episode < 4; ++episode) {
      const int steps = 6 * k + (episode % 2);  // alternate whole and cut-short final steps
      feed_episode(store, episode, steps);
      for (const auto& x : expected_d1(episode, steps, k, 3, base)) d1.push_back(x);
      for (const auto& x : expected_d2(episode, steps, k, 3, base)) d2.push_back(x);
      base += steps;
    }
    expect_view(store, ReplayView::D1, d1);
    expect_view(store, ReplayView::D2, d2);
    // And directly: every frame of a row comes from the episode of its window's actions.
    TransitionBatch batch;
    store.gather(ReplayView::D2, testing::all_positions(store.d2_size()), batch);
    for (int row = 0; row < batch.batch_size; ++row) {
      const int episode = static_cast<int>(batch.window_first_actions[row * 2 + 1]);
      EXPECT_EQ(static_cast<int>(batch.window_second_actions[row * 2 + 1]), episode);
      for (int j = 0; j < 3; ++j) {
        EXPECT_EQ(frame_episode(options, batch.obs_pixels, row, j), episode);
        EXPECT_EQ(frame_episode(options, batch.next_obs_pixels, row, j), episode);
      }
    }
  }
}

TEST(ReplaySemantics, KOneHasAnEmptyD2) {
  ReplayStore store(testing::pixel_options(1));
  feed_episode(store, 0, 20);
  EXPECT_FALSE(store.has_d2());
  EXPECT_EQ(store.d1_size(), 20);
  EXPECT_EQ(store.d2_size(), 0);
  EXPECT_EQ(store.d2_capacity(), 0);
}

TEST(ReplaySemantics, DecisionFramesOnlyStoresOneFramePerAgentStep) {
  ReplayOptions options = testing::pixel_options(8);
  options.store_skipped_frames = false;
  ReplayStore store(options);
  feed_episode(store, 0, 80);
  EXPECT_FALSE(store.has_d2());
  EXPECT_EQ(store.d1_size(), 10);
  EXPECT_EQ(store.memory().frames, 11);  // o_0, o_8, ..., o_80

  ReplayOptions all = testing::pixel_options(8);
  ReplayStore full(all);
  feed_episode(full, 0, 80);
  EXPECT_EQ(full.memory().frames, 81);
}

TEST(ReplaySemantics, AbandonedEpisodeAddsNothingMore) {
  const ReplayOptions options = testing::pixel_options(4);
  ReplayStore store(options);
  store.begin_episode(testing::make_time_step(options, 0, 0));
  store.add_agent_step(testing::make_agent_step(options, 0, 0, 40));
  store.add_agent_step(testing::make_agent_step(options, 0, 4, 40));
  EXPECT_TRUE(store.episode_open());
  // A new episode before this one ended: D2 of the window [4, 8] is never added.
  feed_episode(store, 1, 8);
  std::vector<testing::ExpectedTransition> d1 = expected_d1(0, 40, 4, 3, 0);
  d1.resize(2);
  for (const auto& x : expected_d1(1, 8, 4, 3, 8)) d1.push_back(x);
  std::vector<testing::ExpectedTransition> d2 = expected_d2(0, 40, 4, 3, 0);
  d2.resize(3);
  for (const auto& x : expected_d2(1, 8, 4, 3, 8)) d2.push_back(x);
  expect_view(store, ReplayView::D1, d1);
  expect_view(store, ReplayView::D2, d2);
}

}  // namespace
}  // namespace skipframe
