// Lossless frame compression: the codec round-trips, the frame store keeps references alive, and
// stores with compression on and off give identical samples, on hand-made and rendered frames.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "buffers/frame_codec.h"
#include "buffers/frame_store.h"
#include "buffers/replay_store.h"
#include "core/util/errors.h"
#include "envs/dmc_env.h"
#include "envs/random_actions.h"
#include "replay_fixtures.h"

namespace skipframe {
namespace {

std::vector<std::uint8_t> noise(std::size_t bytes, std::uint64_t seed) {
  std::mt19937_64 generator(seed);
  std::vector<std::uint8_t> out(bytes);
  for (auto& byte : out) byte = static_cast<std::uint8_t>(generator());
  return out;
}

TEST(FrameCodec, RoundTripsWithAndWithoutAReference) {
  const std::size_t bytes = 3 * 20 * 20;
  std::vector<std::uint8_t> reference(bytes), frame(bytes);
  for (std::size_t i = 0; i < bytes; ++i) {
    reference[i] = static_cast<std::uint8_t>(i / 40);
    frame[i] = static_cast<std::uint8_t>(i / 40 + (i % 97 == 0 ? 5 : 0));
  }
  for (FrameCompression compression : {FrameCompression::None, FrameCompression::Lz4, FrameCompression::Zstd}) {
    SCOPED_TRACE(to_string(compression));
    FrameCodec codec(compression, bytes);
    std::vector<std::uint8_t> encoded(codec.max_encoded_bytes()), decoded(bytes);
    const std::uint8_t* no_reference = nullptr;
    const std::uint8_t* with_reference = reference.data();
    for (const std::uint8_t* ref : {no_reference, with_reference}) {
      if (ref != nullptr && !codec.can_reference(ref)) continue;
      const std::size_t size = codec.encode(frame.data(), ref, encoded.data());
      if (compression == FrameCompression::None) {
        EXPECT_EQ(size, bytes);
      } else {
        EXPECT_LT(size, bytes);
      }
      codec.decode(encoded.data(), size, ref, decoded.data());
      EXPECT_EQ(decoded, frame);
    }
  }
}

TEST(FrameCodec, IncompressibleFramesAreStoredRaw) {
  const std::vector<std::uint8_t> frame = noise(3000, 1);
  for (FrameCompression compression : {FrameCompression::Lz4, FrameCompression::Zstd}) {
    FrameCodec codec(compression, frame.size());
    std::vector<std::uint8_t> encoded(codec.max_encoded_bytes()), decoded(frame.size());
    const std::size_t size = codec.encode(frame.data(), nullptr, encoded.data());
    EXPECT_EQ(size, frame.size());
    codec.decode(encoded.data(), size, nullptr, decoded.data());
    EXPECT_EQ(decoded, frame);
  }
}

TEST(FrameCodec, AFrameThatStartsWithTheZstdDictionaryMagicIsNoReference) {
  std::vector<std::uint8_t> frame(300, 9);
  const std::uint8_t magic[4] = {0x37, 0xA4, 0x30, 0xEC};
  std::memcpy(frame.data(), magic, 4);
  EXPECT_FALSE(FrameCodec(FrameCompression::Zstd, frame.size()).can_reference(frame.data()));
  EXPECT_TRUE(FrameCodec(FrameCompression::Lz4, frame.size()).can_reference(frame.data()));

  // A store whose group anchor is such a frame encodes the group without a reference.
  FrameStore store(frame.size(), FrameCompression::Zstd, 10);
  store.append(frame.data(), true);
  std::vector<std::uint8_t> second = frame;
  second[100] = 1;
  store.append(second.data(), false);
  std::vector<std::uint8_t> out(frame.size());
  store.read(0, out.data());
  EXPECT_EQ(out, frame);
  store.read(1, out.data());
  EXPECT_EQ(out, second);
}

TEST(FrameCodec, UnknownCompressionNamesTheKey) {
  try {
    parse_frame_compression("gzip");
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("compression = 'gzip'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("none, lz4 or zstd"), std::string::npos) << e.what();
  }
}

TEST(FrameStore, ReleaseKeepsTheAnchorsOfKeptFrames) {
  const std::size_t bytes = 256;
  FrameStore store(bytes, FrameCompression::Zstd, 4);
  std::vector<std::vector<std::uint8_t>> frames;
  for (int i = 0; i < 10; ++i) {
    std::vector<std::uint8_t> frame(bytes, 7);
    frame[i] = static_cast<std::uint8_t>(100 + i);
    frames.push_back(frame);
    store.append(frame.data(), i == 0);  // groups: 0-3, 4-7, 8-9 (open)
  }
  store.release_before(6);  // frame 6 is encoded against frame 4
  EXPECT_EQ(store.begin_id(), 4);
  store.release_before(9);  // the open group's anchor, 8, stays
  EXPECT_EQ(store.begin_id(), 8);
  std::vector<std::uint8_t> out(bytes);
  for (int id = 8; id < 10; ++id) {
    store.read(id, out.data());
    EXPECT_EQ(out, frames[id]);
  }
  EXPECT_THROW(store.read(7, out.data()), std::out_of_range);
}

TEST(FrameStore, MemoryIsUnmappedWhenFramesLeave) {
  const std::size_t bytes = 3 * 64 * 64;
  FrameStore store(bytes, FrameCompression::None, 0);
  const std::vector<std::uint8_t> frame = noise(bytes, 2);
  for (int i = 0; i < 2000; ++i) store.append(frame.data(), false);
  const std::int64_t full = store.allocated_bytes();
  EXPECT_GE(full, 2000 * static_cast<std::int64_t>(bytes));
  store.release_before(1900);
  EXPECT_LT(store.allocated_bytes(), full / 5);
  EXPECT_EQ(store.payload_bytes(), 100 * static_cast<std::int64_t>(bytes));
}

// Feeds the same episodes into stores that differ only in compression and compares samples.
void expect_identical_samples(const std::vector<ReplayOptions>& variants, int episodes, int steps) {
  std::vector<std::unique_ptr<ReplayStore>> stores;
  for (const ReplayOptions& options : variants) {
    stores.push_back(std::make_unique<ReplayStore>(options));
    for (int episode = 0; episode < episodes; ++episode) testing::feed_episode(*stores.back(), episode, steps);
  }
  for (ReplayView view : {ReplayView::D1, ReplayView::D2}) {
    std::vector<TransitionBatch> batches(stores.size());
    for (std::size_t i = 0; i < stores.size(); ++i) {
      std::mt19937_64 generator(11);
      stores[i]->sample(view, 48, generator, batches[i]);
    }
    for (std::size_t i = 1; i < stores.size(); ++i) {
      SCOPED_TRACE(::testing::Message() << to_string(view) << ": " << to_string(variants[i].compression)
                                        << ", reference_interval " << variants[i].reference_interval);
      EXPECT_EQ(batches[i].obs_pixels, batches[0].obs_pixels);
      EXPECT_EQ(batches[i].next_obs_pixels, batches[0].next_obs_pixels);
      EXPECT_EQ(batches[i].env_steps, batches[0].env_steps);
      EXPECT_EQ(batches[i].rewards, batches[0].rewards);
      EXPECT_EQ(batches[i].window_first_actions, batches[0].window_first_actions);
    }
  }
}

TEST(ReplayCompression, CompressionOnAndOffGiveIdenticalSamples) {
  ReplayOptions raw = testing::pixel_options(4, 3, 16);
  raw.d1_capacity = 60;
  raw.d2_capacity = 170;
  std::vector<ReplayOptions> variants = {raw};
  for (FrameCompression compression : {FrameCompression::Lz4, FrameCompression::Zstd}) {
    for (int interval : {0, 1, 3, 100}) {
      ReplayOptions options = raw;
      options.compression = compression;
      options.reference_interval = interval;
      variants.push_back(options);
    }
  }
  expect_identical_samples(variants, 12, 50);
}

TEST(ReplayCompression, RenderedFramesRoundTripAndShrink) {
  // Real cartpole frames at 32x32, a random policy, as the trainer would store them.
  EnvOptions env_options;
  env_options.observation_kind = ObservationKind::Pixels;
  env_options.image_height = env_options.image_width = 32;
  auto env = make_env("cartpole-swingup", env_options);
  RandomState random(3);
  ReplayOptions raw = replay_options_for(env->spec(), 4);
  raw.d1_capacity = 100;
  raw.d2_capacity = 300;
  ReplayOptions zstd = raw;
  zstd.compression = FrameCompression::Zstd;
  ReplayOptions lz4 = raw;
  lz4.compression = FrameCompression::Lz4;
  ReplayStore stores[] = {ReplayStore(raw), ReplayStore(zstd), ReplayStore(lz4)};

  TimeStep first = env->reset(5);
  for (ReplayStore& store : stores) store.begin_episode(first);
  ActionRepeat repeat(*env, 4);
  for (int t = 0; t < 30; ++t) {
    const AgentStep step = repeat.step(uniform_random_action(env->spec(), random), FrameRendering::All);
    for (ReplayStore& store : stores) store.add_agent_step(step);
  }
  for (ReplayView view : {ReplayView::D1, ReplayView::D2}) {
    TransitionBatch expected, actual;
    const std::int64_t size = view == ReplayView::D1 ? stores[0].d1_size() : stores[0].d2_size();
    stores[0].gather(view, testing::all_positions(size), expected);
    for (int i = 1; i < 3; ++i) {
      stores[i].gather(view, testing::all_positions(size), actual);
      EXPECT_EQ(actual.obs_pixels, expected.obs_pixels) << to_string(view);
      EXPECT_EQ(actual.next_obs_pixels, expected.next_obs_pixels) << to_string(view);
    }
  }
  // Against a reference frame, rendered frames shrink severalfold.
  EXPECT_LT(stores[1].memory().frame_payload_bytes * 3, stores[0].memory().frame_payload_bytes);
  EXPECT_LT(stores[2].memory().frame_payload_bytes * 2, stores[0].memory().frame_payload_bytes);
}

}  // namespace
}  // namespace skipframe
