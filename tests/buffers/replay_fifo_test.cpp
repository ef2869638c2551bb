// FIFO eviction and wrap-around over many episodes: each view holds exactly the last N
// transitions it was given, with their frames intact, and frames nobody needs are dropped.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "buffers/replay_store.h"
#include "replay_fixtures.h"

namespace skipframe {
namespace {

using testing::ExpectedTransition;

std::vector<ExpectedTransition> last(const std::vector<ExpectedTransition>& all, std::int64_t count) {
  const auto begin = all.size() > static_cast<std::size_t>(count) ? all.end() - count : all.begin();
  return {begin, all.end()};
}

struct FifoCase {
  const char* name;
  int k;
  std::int64_t d1_capacity;
  std::int64_t d2_capacity;
  FrameCompression compression;
  int reference_interval;
  bool store_skipped_frames;
};

TEST(ReplayFifo, ViewsHoldExactlyTheLastInsertionsThroughManyWrapArounds) {
  const FifoCase cases[] = {
      {"K=4 D2 shorter than D1", 4, 40, 50, FrameCompression::None, 0, true},
      {"K=4 D2 longer than D1", 4, 13, 150, FrameCompression::Zstd, 7, true},
      {"K=8 paper ratio, lz4", 8, 20, 140, FrameCompression::Lz4, 5, true},
      {"K=2 zstd large groups", 2, 31, 17, FrameCompression::Zstd, 100, true},
      {"K=8 decision frames only", 8, 9, 0, FrameCompression::Zstd, 3, false},
  };
  for (const FifoCase& c : cases) {
    SCOPED_TRACE(c.name);
    ReplayOptions options = testing::pixel_options(c.k, 3, 6);
    options.d1_capacity = c.d1_capacity;
    options.d2_capacity = c.d2_capacity;
    options.compression = c.compression;
    options.reference_interval = c.reference_interval;
    options.store_skipped_frames = c.store_skipped_frames;
    ReplayStore store(options);

    std::vector<ExpectedTransition> d1, d2;
    std::int64_t base = 0;
    std::int64_t most_frames = 0;
    for (int episode = 0; episode < 40; ++episode) {
      const int steps = 5 * c.k + episode % c.k;  // whole and cut-short final agent steps
      testing::feed_episode(store, episode, steps);
      for (const auto& x : testing::expected_d1(episode, steps, c.k, 3, base)) d1.push_back(x);
      if (store.has_d2()) {
        for (const auto& x : testing::expected_d2(episode, steps, c.k, 3, base)) d2.push_back(x);
      }
      base += steps;
      most_frames = std::max(most_frames, store.memory().frames);
      if (episode % 7 == 6 || episode == 39) {
        testing::expect_view(store, ReplayView::D1, last(d1, c.d1_capacity));
        if (store.has_d2()) testing::expect_view(store, ReplayView::D2, last(d2, c.d2_capacity));
      }
    }
    ASSERT_GT(d1.size(), 5 * static_cast<std::size_t>(c.d1_capacity)) << "the test must wrap D1 several times";
    // Frames are dropped as the views move on: what is held stays within the frames the views
    // span, the stacks' history, the open window and one reference group, plus the reset frames
    // of the (short) episodes in that span. Kept forever, it would be ~20x more.
    const std::int64_t spanned = c.store_skipped_frames
                                     ? std::max(c.d1_capacity, c.d2_capacity / (c.k - 1) + 1) * c.k
                                     : c.d1_capacity;
    const std::int64_t history = (c.store_skipped_frames ? c.k : 1) * (3 + 1) + c.reference_interval;
    const auto bound = static_cast<std::int64_t>(1.25 * static_cast<double>(spanned + history)) + 4;
    EXPECT_LE(most_frames, bound);
  }
}

TEST(ReplayFifo, SampledTransitionsAreAmongTheLastInsertions) {
  ReplayOptions options = testing::pixel_options(4, 3, 6);
  options.d1_capacity = 25;
  options.d2_capacity = 60;
  options.compression = FrameCompression::Zstd;
  ReplayStore store(options);
  std::vector<ExpectedTransition> d1, d2;
  std::int64_t base = 0;
  std::mt19937_64 generator(7);
  TransitionBatch batch;
  for (int episode = 0; episode < 30; ++episode) {
    const int steps = 32 + episode % 4;
    testing::feed_episode(store, episode, steps);
    for (const auto& x : testing::expected_d1(episode, steps, 4, 3, base)) d1.push_back(x);
    for (const auto& x : testing::expected_d2(episode, steps, 4, 3, base)) d2.push_back(x);
    base += steps;

    for (ReplayView view : {ReplayView::D1, ReplayView::D2}) {
      const std::vector<ExpectedTransition> live = last(view == ReplayView::D1 ? d1 : d2,
                                                        view == ReplayView::D1 ? 25 : 60);
      const int batch_size = std::min<int>(16, static_cast<int>(live.size()));
      store.sample(view, batch_size, generator, batch);
      for (int row = 0; row < batch_size; ++row) {
        // env steps identify transitions within a view; the row must be that transition, whole.
        auto match = std::find_if(live.begin(), live.end(),
                                  [&](const ExpectedTransition& x) { return x.env_step == batch.env_steps[row]; });
        ASSERT_NE(match, live.end()) << to_string(view) << " sampled env step " << batch.env_steps[row]
                                     << ", which is not among the last insertions";
        testing::expect_row(options, batch, row, *match, view == ReplayView::D2);
      }
    }
  }
}

TEST(ReplayFifo, MemoryIsReturnedAsTheStoreCycles) {
  // 3x32x32 frames in raw 4 MiB blocks: a store that keeps ~2000 frames must not grow while it
  // cycles through ten times that.
  ReplayOptions options = testing::pixel_options(4, 3, 32);
  options.d1_capacity = 500;
  options.d2_capacity = 1500;
  ReplayStore store(options);
  std::int64_t settled = 0;
  for (int episode = 0; episode < 20; ++episode) {
    testing::feed_episode(store, episode, 1000);
    if (episode == 4) settled = store.memory().frame_allocated_bytes;
  }
  EXPECT_LE(store.memory().frame_allocated_bytes, settled + (8 << 20));
  // D1 spans 2000 env steps (two episodes and their reset frames); D2's oldest windows reach
  // into the episode before by a few stacks.
  EXPECT_LE(store.memory().frames, 2000 + 3 + 2 * 3 * 4);
  EXPECT_EQ(store.d1_size(), 500);
  EXPECT_EQ(store.d2_size(), 1500);
}

}  // namespace
}  // namespace skipframe
