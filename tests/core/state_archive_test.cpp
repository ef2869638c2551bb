// StateArchive: named, typed values written and read back exactly; a damaged file (any flipped
// byte, a cut, a foreign file), a missing key or one of another type is refused by name.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/util/errors.h"
#include "core/util/state_archive.h"

namespace skipframe {
namespace {

namespace fs = std::filesystem;

StateArchiveWriter sample_archive() {
  StateArchiveWriter out;
  out.put_int("counters.env_steps", 123456789012345);
  out.put_double("counters.return", -0.1);
  out.put_double("counters.best", -std::numeric_limits<double>::infinity());
  out.put_string("sampler", std::string("state\0with zero", 15));
  out.put_doubles("episode.state", {1.0, 2.5, std::nan("")});
  out.put_floats("episode.frames", {0.25f, -3.0f});
  out.put_bytes("episode.pixels", {0, 255, 7});
  return out;
}

TEST(StateArchive, RoundTripsEveryTypeExactly) {
  const StateArchiveReader in(sample_archive().serialize(), "memory");
  EXPECT_EQ(in.get_int("counters.env_steps"), 123456789012345);
  EXPECT_EQ(in.get_double("counters.return"), -0.1);
  EXPECT_EQ(in.get_double("counters.best"), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(in.get_string("sampler"), std::string("state\0with zero", 15));
  const std::vector<double> state = in.get_doubles("episode.state");
  ASSERT_EQ(state.size(), 3u);
  EXPECT_EQ(state[1], 2.5);
  EXPECT_TRUE(std::isnan(state[2]));
  EXPECT_EQ(in.get_floats("episode.frames"), (std::vector<float>{0.25f, -3.0f}));
  EXPECT_EQ(in.get_bytes("episode.pixels"), (std::vector<std::uint8_t>{0, 255, 7}));
}

TEST(StateArchive, AMissingKeyOrAnotherTypeIsRefusedByName) {
  const StateArchiveReader in(sample_archive().serialize(), "trainer.bin");
  try {
    in.get_int("counters.agent_steps");
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("'counters.agent_steps'"), std::string::npos) << e.what();
  }
  try {
    in.get_int("counters.return");
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("is a number, expected an integer"), std::string::npos) << e.what();
  }
}

TEST(StateArchive, EveryFlippedByteACutOrAForeignFileIsRefused) {
  const std::string bytes = sample_archive().serialize();
  for (std::size_t at = 0; at < bytes.size(); ++at) {
    std::string damaged = bytes;
    damaged[at] = static_cast<char>(damaged[at] ^ 0x10);
    EXPECT_THROW(StateArchiveReader(damaged, "damaged"), UsageError) << "byte " << at;
  }
  for (std::size_t size = 0; size < bytes.size(); size += 7) {
    EXPECT_THROW(StateArchiveReader(bytes.substr(0, size), "cut"), UsageError) << size;
  }
  EXPECT_THROW(StateArchiveReader(std::string("skipframe trainer state"), "foreign"), UsageError);
  // The file path: written atomically, read back, and refused when it is not there.
  const fs::path file = fs::temp_directory_path() / ("skipframe_state_archive_" + std::to_string(::getpid()));
  sample_archive().write(file);
  EXPECT_EQ(StateArchiveReader(file).get_int("counters.env_steps"), 123456789012345);
  fs::remove(file);
  EXPECT_THROW(StateArchiveReader{file}, UsageError);
}

}  // namespace
}  // namespace skipframe
