#include "core/util/tensorboard_events.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <string_view>

#include "core/util/checked_write.h"
#include "core/util/crc32c.h"
#include "core/util/errors.h"

namespace skipframe {
namespace {

// Protobuf wire types (the protobuf encoding guide), the four these messages need.
enum class WireType : std::uint32_t { Varint = 0, Fixed64 = 1, LengthDelimited = 2, Fixed32 = 5 };

// Field numbers of the messages written, as event.proto, summary.proto and tensor.proto number them.
constexpr int kEventWallTime = 1;             // double
constexpr int kEventStep = 2;                 // int64
constexpr int kEventFileVersion = 3;          // string
constexpr int kEventSummary = 5;              // Summary
constexpr int kSummaryValue = 1;              // repeated Summary.Value
constexpr int kValueTag = 1;                  // string
constexpr int kValueSimpleValue = 2;          // float
constexpr int kValueTensor = 8;               // TensorProto
constexpr int kValueMetadata = 9;             // SummaryMetadata
constexpr int kMetadataPluginData = 1;        // SummaryMetadata.PluginData
constexpr int kPluginDataPluginName = 1;      // string
constexpr int kTensorDtype = 1;               // DataType enum
constexpr int kTensorShape = 2;               // TensorShapeProto: empty for a scalar
constexpr int kTensorStringVal = 8;           // repeated bytes
constexpr std::uint64_t kDataTypeString = 7;  // DT_STRING in types.proto

// The version TensorBoard recognises an event file by; all versions start with "brain.Event:".
constexpr std::string_view kFileVersion = "brain.Event:2";

void put_little_endian(std::string& out, std::uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) out += static_cast<char>((value >> (8 * i)) & 0xFFu);
}

// The fields of one protobuf message, encoded in the order they are added.
class ProtoMessage {
 public:
  ProtoMessage& varint(int field, std::uint64_t value) {
    tag(field, WireType::Varint);
    put_varint(value);
    return *this;
  }
  ProtoMessage& float64(int field, double value) {
    std::uint64_t bits = 0;
    static_assert(sizeof(bits) == sizeof(value), "double is 64 bits");
    std::memcpy(&bits, &value, sizeof(bits));
    tag(field, WireType::Fixed64);
    put_little_endian(bytes_, bits, 8);
    return *this;
  }
  ProtoMessage& float32(int field, float value) {
    std::uint32_t bits = 0;
    static_assert(sizeof(bits) == sizeof(value), "float is 32 bits");
    std::memcpy(&bits, &value, sizeof(bits));
    tag(field, WireType::Fixed32);
    put_little_endian(bytes_, bits, 4);
    return *this;
  }
  ProtoMessage& bytes(int field, std::string_view value) {
    tag(field, WireType::LengthDelimited);
    put_varint(value.size());
    bytes_.append(value.data(), value.size());
    return *this;
  }
  ProtoMessage& message(int field, const ProtoMessage& value) { return bytes(field, value.encoded()); }
  const std::string& encoded() const { return bytes_; }

 private:
  void tag(int field, WireType type) {
    put_varint((static_cast<std::uint64_t>(field) << 3) | static_cast<std::uint64_t>(type));
  }
  void put_varint(std::uint64_t value) {
    while (value >= 0x80u) {
      bytes_ += static_cast<char>((value & 0x7Fu) | 0x80u);
      value >>= 7;
    }
    bytes_ += static_cast<char>(value);
  }

  std::string bytes_;
};

// One TFRecord: length, its masked CRC, the data, the data's masked CRC, all little endian.
std::string tfrecord(std::string_view data) {
  std::string length;
  put_little_endian(length, data.size(), 8);
  std::string record = length;
  put_little_endian(record, masked_crc32c(length), 4);
  record.append(data.data(), data.size());
  put_little_endian(record, masked_crc32c(data), 4);
  return record;
}

std::string event_record(std::int64_t step, double wall_time, const ProtoMessage& summary) {
  ProtoMessage event;
  // int64 is encoded as its two's complement bits, so a negative step takes ten bytes.
  event.float64(kEventWallTime, wall_time).varint(kEventStep, static_cast<std::uint64_t>(step));
  event.message(kEventSummary, summary);
  return tfrecord(event.encoded());
}

// simple_value is a float: out-of-range values saturate to +-inf rather than relying on the
// undefined double-to-float conversion of a value float cannot hold.
float to_float32(double value) {
  if (std::isnan(value)) return std::numeric_limits<float>::quiet_NaN();
  if (value > std::numeric_limits<float>::max()) return std::numeric_limits<float>::infinity();
  if (value < -std::numeric_limits<float>::max()) return -std::numeric_limits<float>::infinity();
  return static_cast<float>(value);
}

std::uint64_t read_little_endian(const unsigned char* bytes, int count) {
  std::uint64_t value = 0;
  for (int i = count - 1; i >= 0; --i) value = (value << 8) | bytes[i];
  return value;
}

// Walks the record headers from the start, so that resuming at a size that cuts a record (a wrong
// checkpoint, another file) is refused instead of leaving TensorBoard a broken stream.
void require_record_boundary(const std::filesystem::path& file, std::uint64_t keep_bytes) {
  std::ifstream in(file, std::ios::binary);
  if (!in) usage_error("cannot resume: cannot read the TensorBoard event file {}", file.string());
  constexpr std::uint64_t kHeaderBytes = 12, kFooterBytes = 4;
  std::uint64_t offset = 0;
  while (offset < keep_bytes) {
    unsigned char header[kHeaderBytes];
    in.seekg(static_cast<std::streamoff>(offset));
    if (keep_bytes - offset < kHeaderBytes || !in.read(reinterpret_cast<char*>(header), kHeaderBytes)) break;
    const std::string_view length_bytes(reinterpret_cast<const char*>(header), 8);
    if (masked_crc32c(length_bytes) != read_little_endian(header + 8, 4)) {
      usage_error("cannot resume: {} is not a TensorBoard event file or is corrupt (bad record header at byte {})",
                  file.string(), offset);
    }
    const std::uint64_t length = read_little_endian(header, 8);
    if (length > keep_bytes - offset - kHeaderBytes) break;  // runs past keep_bytes (and guards the sum)
    if (length + kFooterBytes > keep_bytes - offset - kHeaderBytes) break;
    std::string data(static_cast<std::size_t>(length), '\0');
    unsigned char footer[kFooterBytes];
    if (!in.read(data.data(), static_cast<std::streamsize>(length)) ||
        !in.read(reinterpret_cast<char*>(footer), kFooterBytes)) {
      break;
    }
    if (masked_crc32c(data) != read_little_endian(footer, 4)) {
      usage_error("cannot resume: {} is corrupt (bad record data at byte {})", file.string(), offset);
    }
    offset += kHeaderBytes + length + kFooterBytes;
  }
  if (offset != keep_bytes) {
    usage_error("cannot resume: the checkpoint's size of {} ({} bytes) does not end on a record boundary",
                file.string(), keep_bytes);
  }
}

}  // namespace

TensorBoardEventWriter::TensorBoardEventWriter(const std::filesystem::path& file, std::uint64_t keep_bytes)
    : path_(file) {
  if (keep_bytes > 0) {
    if (!std::filesystem::exists(path_)) {
      usage_error("cannot resume: the TensorBoard event file {} is missing", path_.string());
    }
    file_ = std::make_unique<DurableAppendFile>(path_, DurableAppendFile::Mode::Append);
    if (file_->size() < keep_bytes) {
      usage_error("cannot resume: the TensorBoard event file {} has {} bytes, the checkpoint expects at least {}",
                  path_.string(), file_->size(), keep_bytes);
    }
    require_record_boundary(path_, keep_bytes);
    file_->truncate_to(keep_bytes);
    return;
  }
  file_ = std::make_unique<DurableAppendFile>(path_, DurableAppendFile::Mode::CreateNew);
  ProtoMessage event;
  event.float64(kEventWallTime, tensorboard_wall_time()).bytes(kEventFileVersion, kFileVersion);
  file_->append(tfrecord(event.encoded()));
}

TensorBoardEventWriter::~TensorBoardEventWriter() = default;

void TensorBoardEventWriter::write_scalars(std::int64_t step, double wall_time,
                                           const std::vector<std::pair<std::string, double>>& scalars) {
  if (scalars.empty()) return;
  ProtoMessage summary;
  for (const auto& [tag, value] : scalars) {
    ProtoMessage summary_value;
    summary_value.bytes(kValueTag, tag).float32(kValueSimpleValue, to_float32(value));
    summary.message(kSummaryValue, summary_value);
  }
  file_->append(event_record(step, wall_time, summary));
}

void TensorBoardEventWriter::write_text(std::int64_t step, double wall_time, const std::string& tag,
                                        const std::string& text) {
  // The text plugin's content is its TextPluginData at version 0, which encodes to no bytes.
  ProtoMessage plugin_data;
  plugin_data.bytes(kPluginDataPluginName, "text");
  ProtoMessage metadata;
  metadata.message(kMetadataPluginData, plugin_data);
  ProtoMessage tensor;
  tensor.varint(kTensorDtype, kDataTypeString).message(kTensorShape, ProtoMessage()).bytes(kTensorStringVal, text);
  ProtoMessage summary_value;
  summary_value.bytes(kValueTag, tag).message(kValueMetadata, metadata).message(kValueTensor, tensor);
  ProtoMessage summary;
  summary.message(kSummaryValue, summary_value);
  file_->append(event_record(step, wall_time, summary));
}

std::uint64_t TensorBoardEventWriter::size() const { return file_->size(); }

std::string tensorboard_event_file_name(double wall_time, const std::string& host) {
  return fmt::format("events.out.tfevents.{:010d}.{}", static_cast<long long>(std::floor(wall_time)), host);
}

double tensorboard_wall_time() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace skipframe
