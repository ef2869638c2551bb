// Bad settings and misuse get a clear error that names the key or value and what is allowed.
#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "buffers/replay_store.h"
#include "core/util/errors.h"
#include "replay_fixtures.h"

namespace skipframe {
namespace {

// Expects a UsageError whose message contains every one of `fragments`.
void expect_usage_error(const std::function<void()>& action, const std::vector<std::string>& fragments) {
  try {
    action();
    ADD_FAILURE() << "no UsageError; expected one mentioning '" << fragments.front() << "'";
  } catch (const UsageError& e) {
    for (const std::string& fragment : fragments) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << "'" << fragment << "' not in: " << e.what();
    }
  }
}

void expect_bad_options(const std::function<void(ReplayOptions&)>& change, const std::vector<std::string>& fragments) {
  ReplayOptions options = testing::pixel_options(4);
  change(options);
  expect_usage_error([&] { ReplayStore store(options); }, fragments);
}

TEST(ReplayErrors, BadCapacities) {
  expect_bad_options([](ReplayOptions& o) { o.d1_capacity = 0; }, {"d1_capacity = 0", "1.."});
  expect_bad_options([](ReplayOptions& o) { o.d1_capacity = -5; }, {"d1_capacity = -5"});
  expect_bad_options([](ReplayOptions& o) { o.d1_capacity = 5'000'000'000; }, {"d1_capacity = 5000000000"});
  expect_bad_options([](ReplayOptions& o) { o.d2_capacity = 0; }, {"d2_capacity = 0", "decision frames only"});
  expect_bad_options([](ReplayOptions& o) { o.d2_capacity = -1; }, {"d2_capacity = -1"});
  // Without D2 its capacity is not used, so it is not checked.
  ReplayOptions no_d2 = testing::pixel_options(4);
  no_d2.store_skipped_frames = false;
  no_d2.d2_capacity = 0;
  EXPECT_NO_THROW(ReplayStore{no_d2});
}

TEST(ReplayErrors, BadActionRepeatStackAndShapes) {
  expect_bad_options([](ReplayOptions& o) { o.action_repeat = 0; }, {"action_repeat = 0", "1..1000"});
  expect_bad_options([](ReplayOptions& o) { o.action_repeat = -2; }, {"action_repeat = -2"});
  expect_bad_options([](ReplayOptions& o) { o.frame_stack = 0; }, {"frame_stack = 0", "1..64"});
  expect_bad_options([](ReplayOptions& o) { o.frame_stack = 65; }, {"frame_stack = 65"});
  expect_bad_options([](ReplayOptions& o) { o.action_dim = 0; }, {"action_dim = 0"});
  expect_bad_options([](ReplayOptions& o) { o.frame_height = 0; }, {"frame size 0x4"});
  expect_bad_options([](ReplayOptions& o) { o.reference_interval = -1; }, {"reference_interval = -1"});
  expect_bad_options(
      [](ReplayOptions& o) {
        o.observation_kind = ObservationKind::States;
        o.state_dim = 0;
      },
      {"state_dim = 0"});
  expect_bad_options(
      [](ReplayOptions& o) {
        o.observation_kind = ObservationKind::States;
        o.state_dim = 5;
        o.compression = FrameCompression::Zstd;
      },
      {"compression = zstd", "pixel frames only"});
}

TEST(ReplayErrors, BatchSizes) {
  ReplayStore store(testing::pixel_options(4));
  testing::feed_episode(store, 0, 40);  // D1: 10, D2: 27
  std::mt19937_64 generator(0);
  TransitionBatch batch;
  expect_usage_error([&] { store.sample(ReplayView::D1, 11, generator, batch); },
                     {"batch_size = 11", "D1", "holds 10 transitions"});
  expect_usage_error([&] { store.sample(ReplayView::D2, 28, generator, batch); },
                     {"batch_size = 28", "D2", "holds 27"});
  expect_usage_error([&] { store.sample(ReplayView::D1, 0, generator, batch); }, {"batch_size = 0", ">= 1"});
  EXPECT_NO_THROW(store.sample(ReplayView::D1, 10, generator, batch));
  EXPECT_NO_THROW(store.sample(ReplayView::D2, 27, generator, batch));

  ReplayStore empty(testing::pixel_options(4));
  expect_usage_error([&] { empty.sample(ReplayView::D1, 1, generator, batch); }, {"holds 0 transitions"});
}

TEST(ReplayErrors, SamplingAnAbsentD2) {
  std::mt19937_64 generator(0);
  TransitionBatch batch;
  ReplayStore k1(testing::pixel_options(1));
  testing::feed_episode(k1, 0, 10);
  expect_usage_error([&] { k1.sample(ReplayView::D2, 1, generator, batch); }, {"D2 is absent", "action_repeat = 1"});
  ReplayOptions decisions = testing::pixel_options(4);
  decisions.store_skipped_frames = false;
  ReplayStore store(decisions);
  testing::feed_episode(store, 0, 40);
  expect_usage_error([&] { store.sample(ReplayView::D2, 1, generator, batch); },
                     {"D2 is absent", "store_skipped_frames = false"});
}

TEST(ReplayErrors, FeedingMisuse) {
  const ReplayOptions options = testing::pixel_options(4);
  ReplayStore store(options);
  EXPECT_THROW(store.add_agent_step(testing::make_agent_step(options, 0, 0, 40)), std::logic_error);

  TimeStep wrong = testing::make_time_step(options, 0, 0);
  wrong.pixels.resize(10);
  EXPECT_THROW(store.begin_episode(wrong), std::invalid_argument);

  store.begin_episode(testing::make_time_step(options, 0, 0));
  AgentStep short_step = testing::make_agent_step(options, 0, 0, 40);
  short_step.frames.resize(2);  // cut short without the time limit
  EXPECT_THROW(store.add_agent_step(short_step), std::invalid_argument);
  AgentStep bad_action = testing::make_agent_step(options, 0, 0, 40);
  bad_action.action.push_back(1.0);
  EXPECT_THROW(store.add_agent_step(bad_action), std::invalid_argument);

  // The last agent step closes the episode.
  testing::feed_episode(store, 1, 8);
  EXPECT_THROW(store.add_agent_step(testing::make_agent_step(options, 1, 8, 40)), std::logic_error);
}

TEST(ReplayErrors, RawFramesThatCannotFitAreRefusedUpFront) {
  // The paper's largest configuration: K = 8, D1 = 1e5, D2 = 7e5, 3x100x100 frames.
  ReplayOptions options;
  options.frame_height = options.frame_width = 100;
  options.action_repeat = 8;
  const std::int64_t frames = estimated_live_frames(options, 1000);
  // 7e5 D2 transitions at 7 per window and 124 windows per 1000-step episode: 806.45 episodes of
  // 1001 frames (the bench measured 807,263 frames held at full capacity).
  EXPECT_GE(frames, 807'200);
  EXPECT_LE(frames, 807'300);
  expect_usage_error([&] { check_raw_frames_fit(options, 1000, std::int64_t{20} << 30); },
                     {"22.6 GiB of raw frames", "only 20.0 GiB", "compression = zstd"});
  EXPECT_NO_THROW(check_raw_frames_fit(options, 1000, std::int64_t{30} << 30));
  expect_usage_error([&] { check_raw_frames_fit(options, 1000, std::int64_t{23} << 30, std::int64_t{2} << 30); },
                     {"(plus 2.0 GiB headroom)", "only 23.0 GiB"});
  EXPECT_NO_THROW(check_raw_frames_fit(options, 1000, -1));  // unknown: not checked
  options.compression = FrameCompression::Zstd;
  EXPECT_NO_THROW(check_raw_frames_fit(options, 1000, std::int64_t{1} << 30));
}

}  // namespace
}  // namespace skipframe
