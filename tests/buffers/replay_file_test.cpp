// Checkpoints: save and load give back the same store, mid-episode included, so that training
// resumes exactly; a file that does not fit the store is refused with a message.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "buffers/replay_store.h"
#include "core/util/errors.h"
#include "replay_fixtures.h"

namespace skipframe {
namespace {

namespace fs = std::filesystem;

class ReplayFile : public ::testing::Test {
 protected:
  void SetUp() override {
    // Unique per process: ctest runs tests in parallel, and other checkouts may run them too.
    directory_ = fs::temp_directory_path() /
                 ("skipframe_replay_file_test_" + std::to_string(::getpid()) + "_" +
                  ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(directory_);
    fs::create_directories(directory_);
  }
  void TearDown() override { fs::remove_all(directory_); }
  fs::path directory_;
};

ReplayOptions small_options(FrameCompression compression) {
  ReplayOptions options = testing::pixel_options(4, 3, 8);
  options.d1_capacity = 30;
  options.d2_capacity = 70;
  options.compression = compression;
  options.reference_interval = 5;
  return options;
}

void expect_same_views(ReplayStore& a, ReplayStore& b) {
  ASSERT_EQ(a.d1_size(), b.d1_size());
  ASSERT_EQ(a.d2_size(), b.d2_size());
  for (ReplayView view : {ReplayView::D1, ReplayView::D2}) {
    const std::int64_t size = view == ReplayView::D1 ? a.d1_size() : a.d2_size();
    TransitionBatch x, y;
    a.gather(view, testing::all_positions(size), x);
    b.gather(view, testing::all_positions(size), y);
    EXPECT_EQ(x.obs_pixels, y.obs_pixels);
    EXPECT_EQ(x.next_obs_pixels, y.next_obs_pixels);
    EXPECT_EQ(x.actions.size(), y.actions.size());
    EXPECT_EQ(x.rewards, y.rewards);
    EXPECT_EQ(x.env_steps, y.env_steps);
    EXPECT_EQ(x.window_first_actions, y.window_first_actions);
    EXPECT_EQ(x.window_second_actions, y.window_second_actions);
    EXPECT_EQ(x.window_first_weights, y.window_first_weights);
  }
  EXPECT_EQ(a.env_steps_added(), b.env_steps_added());
  EXPECT_EQ(a.memory().frames, b.memory().frames);
  EXPECT_EQ(a.memory().frame_payload_bytes, b.memory().frame_payload_bytes);
}

TEST_F(ReplayFile, RoundTripMidEpisodeAndContinueIdentically) {
  for (FrameCompression compression : {FrameCompression::None, FrameCompression::Zstd, FrameCompression::Lz4}) {
    SCOPED_TRACE(to_string(compression));
    const ReplayOptions options = small_options(compression);
    ReplayStore original(options);
    for (int episode = 0; episode < 5; ++episode) testing::feed_episode(original, episode, 37);
    // Stop inside episode 5, with a D2 window awaiting its second action.
    original.begin_episode(testing::make_time_step(options, 5, 0));
    for (int t = 0; t < 12; t += 4) original.add_agent_step(testing::make_agent_step(options, 5, t, 37));

    const fs::path path = directory_ / "replay.bin";
    original.save(path);
    for (const auto& entry : fs::directory_iterator(directory_)) {
      EXPECT_EQ(entry.path().filename(), "replay.bin") << "a temporary file was left behind";
    }
    ReplayStore restored(options);
    restored.load(path);
    EXPECT_TRUE(restored.episode_open());
    expect_same_views(original, restored);

    // Both go on with the rest of episode 5 and another episode.
    for (ReplayStore* store : {&original, &restored}) {
      for (int t = 12; t < 37; t += 4) store->add_agent_step(testing::make_agent_step(options, 5, t, 37));
      testing::feed_episode(*store, 6, 37);
    }
    expect_same_views(original, restored);
    std::mt19937_64 a(3), b(3);
    TransitionBatch x, y;
    original.sample(ReplayView::D2, 50, a, x);
    restored.sample(ReplayView::D2, 50, b, y);
    EXPECT_EQ(x.obs_pixels, y.obs_pixels);
  }
}

// Stored labels (the oracle's): written in order after each agent step, held while their
// transition is, dropped with it when D2 wraps, and saved and loaded with the rest; an unwritten
// one reads NaN.
TEST_F(ReplayFile, StoredLabelsFollowTheirTransitionsThroughTheRingAndTheFile) {
  ReplayOptions options = small_options(FrameCompression::None);
  options.stored_labels = true;  // D2 holds 70: the episodes below wrap it
  ReplayStore store(options);
  ASSERT_TRUE(store.has_stored_labels());
  // Each label is its D2 id and the dimension: easy to check after any amount of wrapping.
  const auto label_of = [](std::int64_t id) { return std::vector<double>{static_cast<double>(id), 0.5}; };
  const auto label_all = [&](ReplayStore& s) {
    for (std::int64_t id = s.next_unlabelled(); id < s.d2_end_id(); ++id) s.set_stored_label(id, label_of(id));
  };
  for (int episode = 0; episode < 6; ++episode) {
    store.begin_episode(testing::make_time_step(options, episode, 0));
    for (int t = 0; t < 40; t += options.action_repeat) {
      store.add_agent_step(testing::make_agent_step(options, episode, t, 40));
      label_all(store);
    }
  }
  ASSERT_EQ(store.d2_size(), 70);
  ASSERT_GT(store.d2_end_id(), 70);  // it wrapped
  EXPECT_THROW(store.set_stored_label(store.d2_end_id() - 1, label_of(0)), std::logic_error);  // already written
  const auto expect_labels = [&](ReplayStore& s) {
    TransitionBatch batch;
    s.gather(ReplayView::D2, testing::all_positions(s.d2_size()), batch);
    ASSERT_EQ(batch.stored_labels.size(), static_cast<std::size_t>(2 * s.d2_size()));
    const std::int64_t first_id = s.d2_end_id() - s.d2_size();
    for (std::int64_t i = 0; i < s.d2_size(); ++i) {
      EXPECT_EQ(batch.stored_labels[2 * i], static_cast<float>(first_id + i)) << i;
      EXPECT_EQ(batch.stored_labels[2 * i + 1], 0.5f) << i;
    }
  };
  expect_labels(store);
  store.save(directory_ / "replay.bin");
  ReplayStore loaded(options);
  loaded.load(directory_ / "replay.bin");
  expect_labels(loaded);
  EXPECT_EQ(loaded.next_unlabelled(), store.next_unlabelled());
  // Going on from the file labels exactly the transitions the original would.
  loaded.begin_episode(testing::make_time_step(options, 9, 0));
  loaded.add_agent_step(testing::make_agent_step(options, 9, 0, 40));
  loaded.add_agent_step(testing::make_agent_step(options, 9, 4, 40));
  TransitionBatch unlabelled;
  loaded.gather(ReplayView::D2, {loaded.d2_size() - 1}, unlabelled);
  EXPECT_TRUE(std::isnan(unlabelled.stored_labels[0]));  // closed, not yet labelled
  label_all(loaded);
  expect_labels(loaded);
  // A store without labels is refused by a file with them, and the other way round.
  ReplayOptions plain = options;
  plain.stored_labels = false;
  ReplayStore other(plain);
  EXPECT_THROW(other.load(directory_ / "replay.bin"), UsageError);
}

TEST_F(ReplayFile, SavingOverAnExistingFileReplacesIt) {
  const ReplayOptions options = small_options(FrameCompression::Zstd);
  ReplayStore store(options);
  testing::feed_episode(store, 0, 20);
  const fs::path path = directory_ / "replay.bin";
  store.save(path);
  testing::feed_episode(store, 1, 20);
  store.save(path);
  ReplayStore restored(options);
  restored.load(path);
  expect_same_views(store, restored);
}

TEST_F(ReplayFile, AStoreWithOtherOptionsIsRefusedNamingTheKey) {
  const ReplayOptions options = small_options(FrameCompression::Zstd);
  ReplayStore store(options);
  testing::feed_episode(store, 0, 20);
  const fs::path path = directory_ / "replay.bin";
  store.save(path);

  ReplayOptions other = options;
  other.action_repeat = 8;
  other.d2_capacity = 70;
  ReplayStore mismatched(other);
  try {
    mismatched.load(path);
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("action_repeat = 4"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("action_repeat = 8"), std::string::npos) << e.what();
  }
  ReplayOptions other_capacity = options;
  other_capacity.d1_capacity = 31;
  ReplayStore smaller(other_capacity);
  EXPECT_THROW(smaller.load(path), UsageError);
  // A binary that lays the task's simulator state out otherwise (Task::episode_model) is named as the cause.
  ReplayOptions longer_states = options;
  longer_states.physics_state_dim = options.physics_state_dim + 3;
  ReplayStore newer(longer_states);
  try {
    newer.load(path);
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find(fmt::format("was saved with physics_state_dim = {}; this store has "
                                                     "physics_state_dim = {}: the binary that saved it laid the "
                                                     "task's simulator state out otherwise; resume or probe it with "
                                                     "that binary",
                                                     options.physics_state_dim, options.physics_state_dim + 3)),
              std::string::npos)
        << e.what();
  }
}

TEST_F(ReplayFile, TruncatedOrForeignFilesAreRefusedAndLeaveTheStoreEmpty) {
  const ReplayOptions options = small_options(FrameCompression::Zstd);
  ReplayStore store(options);
  testing::feed_episode(store, 0, 40);
  const fs::path path = directory_ / "replay.bin";
  store.save(path);

  const auto size = fs::file_size(path);
  fs::resize_file(path, size - 100);
  ReplayStore restored(options);
  testing::feed_episode(restored, 9, 20);
  try {
    restored.load(path);
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  EXPECT_EQ(restored.d1_size(), 0);
  EXPECT_EQ(restored.memory().frames, 0);
  EXPECT_FALSE(restored.episode_open());

  const fs::path foreign = directory_ / "notes.txt";
  std::ofstream(foreign) << "not a replay store, but long enough to hold a header of some size";
  EXPECT_THROW(restored.load(foreign), UsageError);
  EXPECT_THROW(restored.load(directory_ / "missing.bin"), UsageError);
}

// No byte of a replay file can make the store read outside what it holds: a flipped byte at any
// of a spread of offsets is refused with a UsageError (leaving the store empty) or, where the
// damage is only in values (a pixel, a reward), loads a store whose every transition can be read.
// The checkpoint's hashes refuse such a file before this; load() must hold without them.
TEST_F(ReplayFile, AFlippedByteIsRefusedOrLoadsAStoreThatCanBeReadWhole) {
  for (const FrameCompression compression : {FrameCompression::Zstd, FrameCompression::Lz4, FrameCompression::None}) {
    SCOPED_TRACE(to_string(compression));
    const ReplayOptions options = small_options(compression);
    ReplayStore store(options);
    testing::feed_episode(store, 0, 40);
    testing::feed_episode(store, 1, 24);  // left open: the open episode's cursor is in the file too
    const fs::path path = directory_ / "replay.bin";
    store.save(path);
    std::string original;
    {
      std::ifstream in(path, std::ios::binary);
      original.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    ASSERT_GT(original.size(), 1000u);
    std::vector<std::size_t> offsets;
    // Every byte before the frames (the header, the transitions, the actions), then a spread of the rest.
    for (std::size_t at = 0; at < std::min<std::size_t>(original.size(), 4096); ++at) offsets.push_back(at);
    std::mt19937 random(11);
    for (int i = 0; i < 400; ++i) offsets.push_back(std::uniform_int_distribution<std::size_t>(0, original.size() - 1)(random));
    offsets.push_back(original.size() - 1);
    int refused = 0, loaded = 0;
    bool partial_action_refused = false;  // a ring of actions that starts inside an action
    for (const std::size_t at : offsets) {
      for (const unsigned char flip : {0x01, 0x80, 0xff}) {
        std::string damaged = original;
        damaged[at] = static_cast<char>(damaged[at] ^ flip);
        std::ofstream(path, std::ios::binary | std::ios::trunc) << damaged;
        ReplayStore restored(options);
        try {
          restored.load(path);
        } catch (const UsageError& e) {
          ++refused;
          partial_action_refused |= std::string(e.what()).find("actions are not whole") != std::string::npos;
          EXPECT_EQ(restored.d1_size(), 0) << "byte " << at;
          EXPECT_EQ(restored.memory().frames, 0) << "byte " << at;
          continue;
        }
        ++loaded;
        for (const ReplayView view : {ReplayView::D1, ReplayView::D2}) {
          const std::int64_t size = view == ReplayView::D1 ? restored.d1_size() : restored.d2_size();
          TransitionBatch batch;
          try {
            restored.gather(view, testing::all_positions(size), batch);
          } catch (const UsageError&) {
            ++refused;  // a frame that no longer decodes, named when it is read
          }
        }
      }
    }
    EXPECT_GT(refused, 0);
    EXPECT_GT(loaded, 0) << "some bytes are values only (pixels, rewards)";
    // Found by AddressSanitizer: such a ring made a sample read outside it.
    EXPECT_TRUE(partial_action_refused);
  }
}

}  // namespace
}  // namespace skipframe
