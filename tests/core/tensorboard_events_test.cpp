#include "core/util/tensorboard_events.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/util/crc32c.h"
#include "core/util/errors.h"
#include "tests/support/tensorboard_reader.h"

namespace skipframe {
namespace {

using testing::ReadEvent;
using testing::ReadValue;
using testing::decode_event;
using testing::bitwise_crc32c;
using testing::read_events;
using testing::read_records;
using testing::read_bytes;
using testing::tfrecord_mask;

std::filesystem::path fresh_file(const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() / ("skipframe_tensorboard_" + name + ".tfevents");
  std::filesystem::remove(path);
  return path;
}

void expect_scalar_event(const ReadEvent& event, std::int64_t step, double wall_time,
                         const std::vector<std::pair<std::string, float>>& scalars) {
  EXPECT_FALSE(event.file_version.has_value());
  EXPECT_EQ(event.step, step);
  EXPECT_EQ(event.wall_time, wall_time);
  ASSERT_EQ(event.values.size(), scalars.size());
  for (std::size_t i = 0; i < scalars.size(); ++i) {
    EXPECT_EQ(event.values[i].tag, scalars[i].first);
    ASSERT_TRUE(event.values[i].simple_value.has_value()) << scalars[i].first;
    const float read = *event.values[i].simple_value;
    if (std::isnan(scalars[i].second)) {
      EXPECT_TRUE(std::isnan(read)) << scalars[i].first;
    } else {
      EXPECT_EQ(read, scalars[i].second) << scalars[i].first;
    }
  }
}

std::string bytes_of(std::initializer_list<unsigned> values) {
  std::string bytes;
  for (const unsigned value : values) bytes += static_cast<char>(value);
  return bytes;
}

// ---- CRC-32C ----

// RFC 3720 (iSCSI) appendix B.4 "CRC Examples" prints each CRC as its bytes lowest first ("aa 36 91 8a" is
// 0x8A9136AA); 0xE3069283 is CRC-32C's check value for "123456789" in the catalogue of parametrised CRC algorithms.
TEST(Crc32c, MatchesPublishedTestVectors) {
  std::string ascending, descending;
  for (int i = 0; i < 32; ++i) {
    ascending += static_cast<char>(i);
    descending += static_cast<char>(31 - i);
  }
  EXPECT_EQ(crc32c(std::string(32, '\x00')), 0x8A9136AAu);
  EXPECT_EQ(crc32c(std::string(32, '\xFF')), 0x62A8AB43u);
  EXPECT_EQ(crc32c(ascending), 0x46DD794Eu);
  EXPECT_EQ(crc32c(descending), 0x113FDB5Cu);
  EXPECT_EQ(crc32c("123456789"), 0xE3069283u);
  EXPECT_EQ(crc32c(""), 0u);
}

TEST(Crc32c, TableAgreesWithTheBitwiseDefinition) {
  std::string data;
  std::uint32_t state = 12345;
  for (int i = 0; i < 4096; ++i) {
    state = state * 1103515245u + 12345u;  // a fixed pseudo-random byte stream
    data += static_cast<char>(state >> 24);
  }
  for (const std::size_t length : {0, 1, 2, 3, 7, 8, 9, 31, 32, 33, 255, 256, 1000, 4096}) {
    const std::string_view prefix = std::string_view(data).substr(0, length);
    EXPECT_EQ(crc32c(prefix), bitwise_crc32c(prefix)) << "length " << length;
  }
}

TEST(Crc32c, MaskedIsTheTFRecordRotationAndOffset) {
  EXPECT_EQ(masked_crc32c("123456789"), tfrecord_mask(0xE3069283u));
  EXPECT_EQ(masked_crc32c(""), 0xA282EAD8u);  // the CRC of nothing is 0: only the offset remains
}

// ---- Event files ----

TEST(TensorBoard, FileStartsWithTheFileVersionEvent) {
  const auto path = fresh_file("file_version");
  const double before = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  std::uint64_t size = 0;
  {
    TensorBoardEventWriter writer(path);
    size = writer.size();
  }
  const auto events = read_events(path);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].file_version, std::optional<std::string>("brain.Event:2"));
  EXPECT_FALSE(events[0].has_summary);
  EXPECT_GE(events[0].wall_time, std::floor(before));
  EXPECT_LT(events[0].wall_time, before + 600);
  EXPECT_EQ(size, std::filesystem::file_size(path));
}

TEST(TensorBoard, ScalarsReadBackWithTagsStepsAndWallTimes) {
  const auto path = fresh_file("scalars");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  {
    TensorBoardEventWriter writer(path);
    writer.write_scalars(1000, 1700000000.25, {{"eval/return", 12.5}, {"eval/length", 1000}});
    writer.write_scalars(2000, 1700000060.5, {{"eval/return", 0.1}, {"train/loss", -3.75e-5}});
    writer.write_scalars(3000, 1700000123.125, {{"nan", nan}, {"inf", inf}, {"minus_inf", -inf}, {"huge", 1e300}});
    writer.write_scalars(4000, 1700000200.0, {});  // nothing to write
    writer.write_scalars(-7, 0.0, {{"negative step", 1}});
    writer.write_scalars(std::int64_t{1} << 40, 1.0, {{"big step", 2}});
  }
  const auto events = read_events(path);
  ASSERT_EQ(events.size(), 6u);
  EXPECT_TRUE(events[0].file_version.has_value());
  expect_scalar_event(events[1], 1000, 1700000000.25, {{"eval/return", 12.5f}, {"eval/length", 1000.0f}});
  expect_scalar_event(events[2], 2000, 1700000060.5, {{"eval/return", 0.1f}, {"train/loss", -3.75e-5f}});
  const float float_inf = std::numeric_limits<float>::infinity();
  expect_scalar_event(events[3], 3000, 1700000123.125,
                      {{"nan", std::nanf("")}, {"inf", float_inf}, {"minus_inf", -float_inf}, {"huge", float_inf}});
  expect_scalar_event(events[4], -7, 0.0, {{"negative step", 1.0f}});
  expect_scalar_event(events[5], std::int64_t{1} << 40, 1.0, {{"big step", 2.0f}});
}

// A hand-encoded expectation, byte for byte, of one small event as the protobuf encoding rules give it.
TEST(TensorBoard, EncodesAScalarEventExactly) {
  const auto path = fresh_file("exact");
  {
    TensorBoardEventWriter writer(path);
    writer.write_scalars(5, 1.5, {{"a", 2.0}});
  }
  const auto records = read_records(path);
  ASSERT_EQ(records.size(), 2u);
  const std::string expected = bytes_of({
      0x09, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xF8, 0x3F,  // wall_time = 1.5 (field 1, fixed64)
      0x10, 0x05,                                            // step = 5 (field 2, varint)
      0x2A, 0x0A,                                            // summary (field 5), 10 bytes
      0x0A, 0x08,                                            //   value (field 1), 8 bytes
      0x0A, 0x01, 'a',                                       //     tag = "a" (field 1)
      0x15, 0x00, 0x00, 0x00, 0x40,                          //     simple_value = 2.0f (field 2, fixed32)
  });
  EXPECT_EQ(records[1], expected);

  // The reader's own framing check has teeth: one flipped bit in the data fails its CRC.
  std::string bytes = read_bytes(path);
  bytes[bytes.size() - 6] ^= 0x01;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  EXPECT_THROW(read_records(path), std::runtime_error);
}

TEST(TensorBoard, TextIsAStringScalarOfTheTextPlugin) {
  const auto path = fresh_file("text");
  const std::string text = "| key | value |\n|---|---|\n| lr | 3e-4 |\n\xC3\xA9\n" + std::string(300, 'x');
  {
    TensorBoardEventWriter writer(path);
    writer.write_text(0, 1700000000.5, "config", text);
    writer.write_scalars(10, 1700000001.0, {{"x", 1}});
  }
  const auto events = read_events(path);
  ASSERT_EQ(events.size(), 3u);
  const ReadEvent& event = events[1];
  EXPECT_EQ(event.step, 0);
  EXPECT_EQ(event.wall_time, 1700000000.5);
  ASSERT_EQ(event.values.size(), 1u);
  const ReadValue& value = event.values[0];
  EXPECT_EQ(value.tag, "config");
  EXPECT_FALSE(value.simple_value.has_value());
  EXPECT_EQ(value.plugin_name, "text");
  EXPECT_EQ(value.dtype, std::optional<std::uint64_t>(7));  // DT_STRING
  EXPECT_TRUE(value.has_tensor_shape);
  EXPECT_EQ(value.tensor_shape_bytes, 0u);  // no dimensions: a scalar
  EXPECT_EQ(value.string_val, std::vector<std::string>{text});
  expect_scalar_event(events[2], 10, 1700000001.0, {{"x", 1.0f}});
}

TEST(TensorBoard, ResumeKeepsTheCheckpointedRecordsAndDropsTheRest) {
  const auto path = fresh_file("resume");
  std::uint64_t checkpoint = 0;
  {
    TensorBoardEventWriter writer(path);
    writer.write_scalars(1, 10.0, {{"r", 1}});
    writer.write_text(1, 10.5, "note", "first");
    writer.write_scalars(2, 20.0, {{"r", 2}});
    checkpoint = writer.size();
    writer.write_scalars(3, 30.0, {{"r", 3}});
    writer.write_scalars(4, 40.0, {{"r", 4}});
  }
  std::ofstream(path, std::ios::binary | std::ios::app) << std::string("\x20\x00\x00\x00\x00", 5);  // a kill mid-record
  EXPECT_THROW(read_events(path), std::runtime_error);
  {
    TensorBoardEventWriter writer(path, checkpoint);
    EXPECT_EQ(writer.size(), checkpoint);
    writer.write_scalars(30, 300.0, {{"r", 30}});
    writer.write_scalars(40, 400.0, {{"r", 40}, {"s", 41}});
  }
  const auto events = read_events(path);  // throws on any partial or corrupt record
  ASSERT_EQ(events.size(), 6u);
  EXPECT_TRUE(events[0].file_version.has_value());
  expect_scalar_event(events[1], 1, 10.0, {{"r", 1.0f}});
  EXPECT_EQ(events[2].values.at(0).string_val, std::vector<std::string>{"first"});
  expect_scalar_event(events[3], 2, 20.0, {{"r", 2.0f}});
  expect_scalar_event(events[4], 30, 300.0, {{"r", 30.0f}});
  expect_scalar_event(events[5], 40, 400.0, {{"r", 40.0f}, {"s", 41.0f}});

  // Resuming at the file's exact size keeps everything and appends.
  const std::uint64_t whole = std::filesystem::file_size(path);
  {
    TensorBoardEventWriter writer(path, whole);
    writer.write_scalars(50, 500.0, {{"r", 50}});
  }
  EXPECT_EQ(read_events(path).size(), 7u);
}

std::string usage_error_message(const std::function<void()>& action) {
  try {
    action();
  } catch (const UsageError& error) {
    return error.what();
  }
  ADD_FAILURE() << "no UsageError";
  return "";
}

TEST(TensorBoard, RefusesAFileShorterThanTheCheckpoint) {
  const auto path = fresh_file("short");
  std::uint64_t size = 0;
  {
    TensorBoardEventWriter writer(path);
    writer.write_scalars(1, 1.0, {{"r", 1}});
    size = writer.size();
  }
  const std::string message = usage_error_message([&] { TensorBoardEventWriter{path, size + 1}; });
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  EXPECT_EQ(std::filesystem::file_size(path), size);  // left as it was
}

TEST(TensorBoard, RefusesACheckpointInsideARecordAMissingFileAndOverwriting) {
  const auto path = fresh_file("refuse");
  std::uint64_t first_record = 0;
  {
    TensorBoardEventWriter writer(path);
    first_record = writer.size();
    writer.write_scalars(1, 1.0, {{"r", 1}});
  }
  const std::uint64_t size = std::filesystem::file_size(path);
  for (const std::uint64_t inside : {std::uint64_t{1}, first_record - 1, first_record + 5, size - 1}) {
    const std::string message = usage_error_message([&] { TensorBoardEventWriter{path, inside}; });
    EXPECT_NE(message.find(path.string()), std::string::npos) << inside << ": " << message;
  }
  EXPECT_EQ(std::filesystem::file_size(path), size);
  EXPECT_NE(usage_error_message([&] { TensorBoardEventWriter{path}; }).find(path.string()), std::string::npos);

  const auto missing = fresh_file("missing");
  const std::string missing_message = usage_error_message([&] { TensorBoardEventWriter{missing, 100}; });
  EXPECT_NE(missing_message.find(missing.string()), std::string::npos) << missing_message;

  const auto not_events = fresh_file("not_events");
  std::ofstream(not_events) << "eval_step,return\n1000,12.5\n";
  const std::string not_events_message = usage_error_message([&] { TensorBoardEventWriter{not_events, 20}; });
  EXPECT_NE(not_events_message.find(not_events.string()), std::string::npos) << not_events_message;
}

TEST(TensorBoard, RefusesAResumeOverARecordWhoseDataIsCorrupt) {
  const auto path = fresh_file("corrupt_data");
  std::uint64_t first_record = 0;
  {
    TensorBoardEventWriter writer(path);
    first_record = writer.size();
    writer.write_scalars(1, 1.0, {{"reward", 1}});
  }
  const std::uint64_t size = std::filesystem::file_size(path);
  {
    std::fstream file(path, std::ios::binary | std::ios::in | std::ios::out);
    file.seekp(static_cast<std::streamoff>(first_record + 12 + 3));  // inside the second record's data
    file.put('\x7f');
  }
  const std::string message = usage_error_message([&] { TensorBoardEventWriter{path, size}; });
  EXPECT_NE(message.find("bad record data at byte " + std::to_string(first_record)), std::string::npos) << message;
  EXPECT_EQ(std::filesystem::file_size(path), size);
}

TEST(TensorBoard, EventFileNameFollowsTensorFlow) {
  EXPECT_EQ(tensorboard_event_file_name(1700000000.9, "node7"), "events.out.tfevents.1700000000.node7");
  // TensorFlow pads the seconds to ten digits.
  EXPECT_EQ(tensorboard_event_file_name(12.0, "h"), "events.out.tfevents.0000000012.h");
}

}  // namespace
}  // namespace skipframe
