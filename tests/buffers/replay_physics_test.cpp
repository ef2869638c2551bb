// The physics states a replay store keeps with its frames (ReplayOptions::physics_state_dim):
// each transition finds the states of its o_u and of next_obs's newest frame, they leave with
// their frames, and they survive save/load.
#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include "buffers/replay_store.h"
#include "core/util/errors.h"
#include "tests/buffers/replay_fixtures.h"

namespace skipframe {
namespace {

constexpr int kPhysicsDim = 3;
constexpr int kEpisodeSteps = 37;

ReplayOptions physics_options(int k, bool skipped = true) {
  ReplayOptions options = testing::pixel_options(k);
  options.physics_state_dim = kPhysicsDim;
  options.store_skipped_frames = skipped;
  options.d1_capacity = 30;
  options.d2_capacity = 60;
  return options;
}

// Every transition's two physics states are those of the env steps its frames come from. The
// fixture's frames spell their env step and episode in their first bytes.
void expect_physics_match_frames(ReplayStore& store, ReplayView view) {
  const std::int64_t size = view == ReplayView::D1 ? store.d1_size() : store.d2_size();
  ASSERT_GT(size, 0);
  const int stack = store.options().frame_stack;
  const std::size_t frame_bytes = store.options().frame_bytes();
  for (std::int64_t position = 0; position < size; ++position) {
    TransitionBatch batch;
    store.gather(view, {position}, batch);
    const std::uint8_t* obs = batch.obs_pixels.data() + (stack - 1) * frame_bytes;
    const std::uint8_t* next = batch.next_obs_pixels.data() + (stack - 1) * frame_bytes;
    const auto [obs_frame, next_frame] = store.newest_frame_ids(view, position);
    for (const auto& [pixels, frame] : {std::pair{obs, obs_frame}, std::pair{next, next_frame}}) {
      const int step = pixels[0] | (pixels[1] << 8);
      const int episode = pixels[2] | (pixels[3] << 8);
      const double* physics = store.physics_state(frame);
      ASSERT_NE(physics, nullptr);
      for (int i = 0; i < kPhysicsDim; ++i) {
        EXPECT_EQ(physics[i], testing::physics_value(episode, step, i)) << "position " << position;
      }
    }
  }
}

TEST(ReplayPhysics, EveryTransitionFindsTheStatesOfItsFrames) {
  for (bool skipped : {true, false}) {
    SCOPED_TRACE(skipped ? "all frames" : "decision frames only");
    ReplayStore store(physics_options(4, skipped));
    // Enough episodes for both rings to wrap: states must leave with their frames.
    for (int episode = 0; episode < 8; ++episode) testing::feed_episode(store, episode, kEpisodeSteps);
    expect_physics_match_frames(store, ReplayView::D1);
    if (skipped) expect_physics_match_frames(store, ReplayView::D2);
    // Only the frames held keep a state: the store's physics memory is bounded by its frames.
    const ReplayMemory memory = store.memory();
    EXPECT_LE(memory.physics_bytes, static_cast<std::int64_t>(2 * 8 * kPhysicsDim) * memory.frames + 64 * 8 * 8);
  }
}

TEST(ReplayPhysics, StatesSurviveSaveAndLoad) {
  const auto path = std::filesystem::temp_directory_path() / "skipframe_replay_physics.bin";
  const ReplayOptions options = physics_options(4);
  ReplayStore original(options);
  for (int episode = 0; episode < 3; ++episode) testing::feed_episode(original, episode, kEpisodeSteps);
  original.save(path);
  ReplayStore restored(options);
  restored.load(path);
  ASSERT_EQ(restored.d2_size(), original.d2_size());
  for (std::int64_t position = 0; position < restored.d2_size(); ++position) {
    const auto ids = restored.newest_frame_ids(ReplayView::D2, position);
    EXPECT_EQ(ids, original.newest_frame_ids(ReplayView::D2, position));
    for (std::int64_t frame : {ids.first, ids.second}) {
      for (int i = 0; i < kPhysicsDim; ++i) {
        EXPECT_EQ(restored.physics_state(frame)[i], original.physics_state(frame)[i]);
      }
    }
  }
  // A store without physics states is another layout: refused, naming the option.
  ReplayOptions without = options;
  without.physics_state_dim = 0;
  ReplayStore other(without);
  try {
    other.load(path);
    ADD_FAILURE() << "a store of another layout loaded the file";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("physics_state_dim"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

// A file whose states lack the task's episode model values (an older binary's layout) loads only
// when asked to complete them: each state is handed over with its frame's observation, and what the
// completion appends is what the store then holds.
TEST(ReplayPhysics, AnOlderLayoutsStatesAreCompletedFromTheirFramesOnlyWhenAsked) {
  const auto path = std::filesystem::temp_directory_path() / "skipframe_replay_physics_older.bin";
  ReplayOptions options = testing::state_options(4);
  options.physics_state_dim = kPhysicsDim;
  options.d1_capacity = 30;
  options.d2_capacity = 60;
  ReplayStore older(options);
  for (int episode = 0; episode < 8; ++episode) testing::feed_episode(older, episode, kEpisodeSteps);  // wrapped
  older.save(path);
  ReplayOptions wider = options;
  wider.physics_state_dim = kPhysicsDim + 2;
  ReplayStore plain(wider);
  try {
    plain.load(path);
    ADD_FAILURE() << "load() took another layout";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("physics_state_dim = 3"), std::string::npos) << e.what();
  }
  // The fixture's observation starts with its episode and step: appended, they name the frame.
  int completed_states = 0;
  const ReplayStore::PhysicsCompletion append_episode_and_step = [&](const std::vector<double>& observation,
                                                                      std::vector<double>& state) {
    ASSERT_EQ(observation.size(), 4u);
    ASSERT_EQ(state.size(), static_cast<std::size_t>(kPhysicsDim));
    state.push_back(observation[0]);
    state.push_back(observation[1]);
    ++completed_states;
  };
  ReplayStore completed(wider);
  ASSERT_TRUE(completed.load_completing_physics(path, 2, append_episode_and_step));
  EXPECT_GT(completed_states, 0);
  ASSERT_EQ(completed.d2_size(), older.d2_size());
  ASSERT_GT(completed.d1_size(), 0);
  for (ReplayView view : {ReplayView::D1, ReplayView::D2}) {
    const std::int64_t size = view == ReplayView::D1 ? completed.d1_size() : completed.d2_size();
    for (std::int64_t position = 0; position < size; ++position) {
      const auto ids = completed.newest_frame_ids(view, position);
      for (std::int64_t frame : {ids.first, ids.second}) {
        const double* state = completed.physics_state(frame);
        for (int i = 0; i < kPhysicsDim; ++i) EXPECT_EQ(state[i], older.physics_state(frame)[i]);
        // physics_value(episode, step, 0) = 1000 episode + step
        EXPECT_EQ(1000.0 * state[kPhysicsDim] + state[kPhysicsDim + 1], state[0]) << "frame " << frame;
      }
    }
  }
  // The current layout loads as it is, completing nothing; another count of missing values is refused.
  ReplayStore same(options);
  completed_states = 0;
  EXPECT_FALSE(same.load_completing_physics(path, 2, append_episode_and_step));
  EXPECT_EQ(completed_states, 0);
  EXPECT_EQ(same.d2_size(), older.d2_size());
  // A failed load leaves the store empty, whatever it held: another count of missing values, or
  // a completion that appends another count.
  ReplayStore failed(wider);
  ASSERT_TRUE(failed.load_completing_physics(path, 2, append_episode_and_step));
  ASSERT_GT(failed.d2_size(), 0);
  EXPECT_THROW(failed.load_completing_physics(path, 3, append_episode_and_step), UsageError);
  EXPECT_EQ(failed.d1_size(), 0);
  EXPECT_EQ(failed.d2_size(), 0);
  ASSERT_TRUE(failed.load_completing_physics(path, 2, append_episode_and_step));
  const ReplayStore::PhysicsCompletion one_short = [](const std::vector<double>&, std::vector<double>& state) {
    state.push_back(0.0);
  };
  EXPECT_THROW(failed.load_completing_physics(path, 2, one_short), std::logic_error);
  EXPECT_EQ(failed.d1_size(), 0);
  EXPECT_EQ(failed.d2_size(), 0);
  std::filesystem::remove(path);
}

TEST(ReplayPhysics, AFrameWithoutItsStateIsRefused) {
  const ReplayOptions options = physics_options(4);
  ReplayStore store(options);
  TimeStep first = testing::make_time_step(options, 0, 0);
  first.physics.pop_back();
  EXPECT_THROW(store.begin_episode(first), std::invalid_argument);
  ReplayStore without(testing::pixel_options(4));
  EXPECT_EQ(without.physics_state(0), nullptr);  // keeps none
  EXPECT_FALSE(without.has_physics());
}

}  // namespace
}  // namespace skipframe
