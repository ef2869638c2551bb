// Sampling: reproducible from the generator, batches with exactly the documented shapes and
// types, uniform over a view, and no allocation once the batch is sized.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <random>
#include <type_traits>

#include "buffers/replay_store.h"
#include "buffers/uniform_index.h"
#include "replay_fixtures.h"

// Counts operator new calls while armed, to show that sampling allocates nothing. Replacing the
// global operator new is allowed once per program; this test binary has no other replacement.
// GCC cannot see that the replaced operator new is malloc, hence its mismatch warning.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t bytes) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(bytes == 0 ? 1 : bytes)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace skipframe {
namespace {

ReplayStore filled_store(const ReplayOptions& options, int episodes = 6, int steps = 64) {
  ReplayStore store(options);
  for (int episode = 0; episode < episodes; ++episode) testing::feed_episode(store, episode, steps);
  return store;
}

TEST(ReplaySampling, SameGeneratorStateGivesTheSameBatch) {
  ReplayOptions options = testing::pixel_options(4, 3, 8);
  options.compression = FrameCompression::Zstd;
  ReplayStore store = filled_store(options);
  for (ReplayView view : {ReplayView::D1, ReplayView::D2}) {
    std::mt19937_64 a(42), b(42), c(43);
    TransitionBatch first, second, other;
    store.sample(view, 32, a, first);
    store.sample(view, 32, b, second);
    store.sample(view, 32, c, other);
    EXPECT_EQ(first.env_steps, second.env_steps);
    EXPECT_EQ(first.obs_pixels, second.obs_pixels);
    EXPECT_EQ(first.next_obs_pixels, second.next_obs_pixels);
    EXPECT_EQ(first.rewards, second.rewards);
    EXPECT_NE(first.env_steps, other.env_steps);
    // The generator advanced identically, so the next batches agree too.
    store.sample(view, 32, a, first);
    store.sample(view, 32, b, second);
    EXPECT_EQ(first.env_steps, second.env_steps);
  }
}

TEST(ReplaySampling, BatchesHaveTheDocumentedShapesAndTypes) {
  static_assert(std::is_same_v<decltype(TransitionBatch::obs_pixels)::value_type, std::uint8_t>);
  static_assert(std::is_same_v<decltype(TransitionBatch::next_obs_pixels)::value_type, std::uint8_t>);
  static_assert(std::is_same_v<decltype(TransitionBatch::obs_states)::value_type, float>);
  static_assert(std::is_same_v<decltype(TransitionBatch::actions)::value_type, float>);
  static_assert(std::is_same_v<decltype(TransitionBatch::rewards)::value_type, float>);
  static_assert(std::is_same_v<decltype(TransitionBatch::not_done)::value_type, float>);
  static_assert(std::is_same_v<decltype(TransitionBatch::env_steps)::value_type, std::int64_t>);

  const int batch_size = 20;
  {
    ReplayOptions options = testing::pixel_options(4, 3, 10);
    ReplayStore store = filled_store(options);
    TransitionBatch batch;
    std::mt19937_64 generator(1);
    store.sample(ReplayView::D1, batch_size, generator, batch);
    EXPECT_EQ(batch.kind, ObservationKind::Pixels);
    EXPECT_EQ(batch.batch_size, batch_size);
    EXPECT_EQ(batch.channels, 9);  // F * 3
    EXPECT_EQ(batch.height, 10);
    EXPECT_EQ(batch.width, 10);
    EXPECT_EQ(batch.action_dim, 2);
    EXPECT_EQ(batch.obs_pixels.size(), std::size_t{batch_size} * 9 * 10 * 10);  // [B, F*3, H, W]
    EXPECT_EQ(batch.next_obs_pixels.size(), batch.obs_pixels.size());
    EXPECT_TRUE(batch.obs_states.empty());
    EXPECT_EQ(batch.actions.size(), std::size_t{batch_size} * 2);
    EXPECT_EQ(batch.rewards.size(), std::size_t{batch_size});
    EXPECT_EQ(batch.not_done, std::vector<float>(batch_size, 1.0f));
    EXPECT_EQ(batch.env_steps.size(), std::size_t{batch_size});
    EXPECT_TRUE(batch.window_first_actions.empty());
    EXPECT_TRUE(batch.window_first_weights.empty());

    store.sample(ReplayView::D2, batch_size, generator, batch);
    EXPECT_EQ(batch.window_first_actions.size(), std::size_t{batch_size} * 2);
    EXPECT_EQ(batch.window_second_actions.size(), std::size_t{batch_size} * 2);
    EXPECT_EQ(batch.window_first_weights.size(), std::size_t{batch_size});
    for (float action : batch.actions) EXPECT_TRUE(std::isnan(action)) << "D2 actions await the relabeler";
    for (float weight : batch.window_first_weights) {
      EXPECT_GT(weight, 0.0f);
      EXPECT_LT(weight, 1.0f);
    }
  }
  {
    ReplayOptions options = testing::state_options(2, 3);
    ReplayStore store = filled_store(options);
    TransitionBatch batch;
    std::mt19937_64 generator(1);
    store.sample(ReplayView::D2, batch_size, generator, batch);
    EXPECT_EQ(batch.kind, ObservationKind::States);
    EXPECT_EQ(batch.channels, 12);  // F * state_dim
    EXPECT_EQ(batch.height, 0);
    EXPECT_EQ(batch.obs_states.size(), std::size_t{batch_size} * 12);  // [B, F*state_dim]
    EXPECT_EQ(batch.next_obs_states.size(), std::size_t{batch_size} * 12);
    EXPECT_TRUE(batch.obs_pixels.empty());
  }
}

TEST(ReplaySampling, SamplingAllocatesNothingOnceTheBatchIsSized) {
  ReplayOptions options = testing::pixel_options(8, 3, 16);
  options.compression = FrameCompression::Zstd;
  ReplayStore store = filled_store(options, 4, 200);
  TransitionBatch d1, d2;
  store.prepare_batch(d1, 64, ReplayView::D1);
  store.prepare_batch(d2, 64, ReplayView::D2);
  const std::uint8_t* d1_obs = d1.obs_pixels.data();
  std::mt19937_64 generator(5);
  g_allocations = 0;
  g_counting = true;
  for (int i = 0; i < 20; ++i) {
    store.sample(ReplayView::D1, 64, generator, d1);
    store.sample(ReplayView::D2, 64, generator, d2);
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_EQ(d1.obs_pixels.data(), d1_obs);
}

TEST(ReplaySampling, IsUniformOverAView) {
  ReplayOptions options = testing::state_options(1);
  options.d1_capacity = 10;
  ReplayStore store = filled_store(options, 1, 30);  // D1 holds env steps 20..29
  std::mt19937_64 generator(9);
  TransitionBatch batch;
  std::vector<int> counts(10, 0);
  for (int i = 0; i < 1000; ++i) {
    store.sample(ReplayView::D1, 10, generator, batch);
    for (std::int64_t step : batch.env_steps) {
      ASSERT_GE(step, 20);
      ASSERT_LT(step, 30);
      ++counts[static_cast<std::size_t>(step - 20)];
    }
  }
  // 10,000 draws, 1,000 expected per transition: a fair draw stays within +-15% (5 sigma).
  for (int count : counts) {
    EXPECT_GT(count, 850);
    EXPECT_LT(count, 1150);
  }
}

TEST(UniformIndex, StaysInRangeAndCoversIt) {
  std::mt19937_64 generator(3);
  EXPECT_EQ(uniform_index(generator, 1), 0u);
  std::vector<int> seen(7, 0);
  for (int i = 0; i < 7000; ++i) {
    const std::uint64_t value = uniform_index(generator, 7);
    ASSERT_LT(value, 7u);
    ++seen[value];
  }
  for (int count : seen) EXPECT_GT(count, 800);
  const std::uint64_t huge = (std::uint64_t{1} << 63) + 12345;
  for (int i = 0; i < 100; ++i) EXPECT_LT(uniform_index(generator, huge), huge);
}

}  // namespace
}  // namespace skipframe
