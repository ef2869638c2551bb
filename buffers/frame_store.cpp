#include "buffers/frame_store.h"

#include <sys/mman.h>

#include <algorithm>
#include <cstring>
#include <new>
#include <stdexcept>
#include <vector>

#include "core/util/binary_file.h"
#include "core/util/errors.h"

namespace skipframe {
namespace {

// Large enough that the unused tail of each block (less than one encoded frame) is noise and the
// mapping count stays in the thousands for tens of gigabytes; small enough that the granularity
// at which memory returns is a fraction of a percent of a full store.
constexpr std::size_t kMinBlockBytes = std::size_t{4} << 20;
constexpr std::size_t kBlocksFramesAtLeast = 16;
constexpr std::size_t kPageBytes = 4096;
constexpr std::size_t kCacheLineBytes = 64;

}  // namespace

FrameStore::Block::Block(std::size_t bytes) : bytes_(bytes) {
  void* mapped = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (mapped == MAP_FAILED) throw std::bad_alloc();
  data_ = static_cast<std::uint8_t*>(mapped);
}

FrameStore::Block::Block(Block&& other) noexcept : data_(other.data_), bytes_(other.bytes_) {
  other.data_ = nullptr;
  other.bytes_ = 0;
}

FrameStore::Block& FrameStore::Block::operator=(Block&& other) noexcept {
  if (this != &other) {
    if (data_ != nullptr) ::munmap(data_, bytes_);
    data_ = other.data_;
    bytes_ = other.bytes_;
    other.data_ = nullptr;
    other.bytes_ = 0;
  }
  return *this;
}

FrameStore::Block::~Block() {
  if (data_ != nullptr) ::munmap(data_, bytes_);
}

FrameStore::FrameStore(std::size_t frame_bytes, FrameCompression compression, int reference_interval)
    : codec_(compression, frame_bytes), reference_interval_(reference_interval) {
  if (reference_interval < 0) {
    usage_error("reference_interval = {} is out of range: it must be >= 0 (0: encode every frame on its own)",
                reference_interval);
  }
  const std::size_t wanted = std::max(kMinBlockBytes, kBlocksFramesAtLeast * codec_.max_encoded_bytes());
  block_bytes_ = (wanted + kPageBytes - 1) / kPageBytes * kPageBytes;
}

std::uint8_t* FrameStore::reserve_space(std::size_t bytes) {
  if (blocks_.empty() || block_used_ + bytes > block_bytes_) {
    blocks_.push_back(Block(block_bytes_));
    block_used_ = 0;
  }
  return blocks_.back().data() + block_used_;
}

const std::uint8_t* FrameStore::encoded_data(const Locator& locator) const {
  return blocks_.at_id(locator.block).data() + locator.offset;
}

std::int64_t FrameStore::push_encoded(const std::uint8_t* encoded, std::uint32_t size, std::int64_t reference) {
  std::uint8_t* destination = reserve_space(size);
  if (destination != encoded) std::memcpy(destination, encoded, size);
  Locator locator;
  locator.reference = reference;
  locator.block = blocks_.end_id() - 1;
  locator.offset = static_cast<std::uint32_t>(block_used_);
  locator.size = size;
  index_.push_back(locator);
  block_used_ += size;
  payload_bytes_ += size;
  return index_.end_id() - 1;
}

std::int64_t FrameStore::append(const std::uint8_t* frame, bool starts_episode) {
  const std::int64_t id = index_.end_id();
  const bool grouped = codec_.compression() != FrameCompression::None && reference_interval_ > 0;
  std::int64_t reference = -1;
  bool store_raw = false;
  if (grouped) {
    if (starts_episode || !group_open_ || group_frames_ == reference_interval_) {
      group_open_ = true;
      group_frames_ = 0;
      group_anchor_ = codec_.can_reference(frame) ? id : -1;
      store_raw = group_anchor_ == id;
    } else {
      // Recorded even when the encoding falls back to raw, so that references never decrease
      // with the id, which release_before relies on.
      reference = group_anchor_;
    }
    ++group_frames_;
  }
  // Encode straight into the block: no copy for the common, compressible case.
  std::uint8_t* destination = reserve_space(codec_.max_encoded_bytes());
  std::size_t size = codec_.frame_bytes();
  if (store_raw) {
    std::memcpy(destination, frame, size);
  } else {
    const std::uint8_t* raw_reference = reference >= 0 ? encoded_data(index_.at_id(reference)) : nullptr;
    size = codec_.encode(frame, raw_reference, destination);
  }
  push_encoded(destination, static_cast<std::uint32_t>(size), reference);
  return id;
}

void FrameStore::read(std::int64_t id, std::uint8_t* out) {
  if (id < index_.begin_id() || id >= index_.end_id()) {
    throw std::out_of_range("FrameStore::read: frame " + std::to_string(id) + " is not live");
  }
  const Locator& locator = index_.at_id(id);
  const std::uint8_t* reference = locator.reference >= 0 ? encoded_data(index_.at_id(locator.reference)) : nullptr;
  codec_.decode(encoded_data(locator), locator.size, reference, out);
}

void FrameStore::prefetch(std::int64_t id) const {
  const Locator& locator = index_.at_id(id);
  auto touch = [](const std::uint8_t* data, std::size_t bytes) {
    // Into L2 (locality 1): a row's frames and references exceed L1.
    for (std::size_t offset = 0; offset < bytes; offset += kCacheLineBytes) __builtin_prefetch(data + offset, 0, 1);
  };
  touch(encoded_data(locator), locator.size);
  if (locator.reference >= 0) touch(encoded_data(index_.at_id(locator.reference)), codec_.frame_bytes());
}

void FrameStore::release_before(std::int64_t id) {
  std::int64_t keep_from = std::min(id, index_.end_id());
  if (keep_from < index_.end_id()) {
    const std::int64_t reference = index_.at_id(keep_from).reference;
    if (reference >= 0) keep_from = std::min(keep_from, reference);
  }
  if (group_anchor_ >= 0) keep_from = std::min(keep_from, group_anchor_);
  if (keep_from <= index_.begin_id()) return;
  const std::int64_t count = keep_from - index_.begin_id();
  for (std::int64_t i = 0; i < count; ++i) payload_bytes_ -= index_[static_cast<std::size_t>(i)].size;
  index_.pop_front(static_cast<std::size_t>(count));
  // Every block before the one holding the oldest kept frame is free; the newest block stays,
  // since appends continue in it.
  const std::int64_t first_needed = index_.empty() ? blocks_.end_id() - 1 : index_.front().block;
  while (blocks_.size() > 1 && blocks_.begin_id() < first_needed) blocks_.pop_front();
}

void FrameStore::clear() {
  index_.reset(0);
  blocks_.reset(0);
  block_used_ = 0;
  payload_bytes_ = 0;
  group_open_ = false;
  group_anchor_ = -1;
  group_frames_ = 0;
}

std::int64_t FrameStore::allocated_bytes() const {
  return static_cast<std::int64_t>(blocks_.size() * block_bytes_ + index_.allocated_bytes() +
                                   blocks_.allocated_bytes());
}

namespace {
constexpr std::uint64_t kFrameStoreTag = 0x31454d4152465346ULL;  // "FSFRAME1"
}

void FrameStore::save(BinaryFileWriter& out) const {
  out.write_value(kFrameStoreTag);
  out.write_value<std::uint64_t>(codec_.frame_bytes());
  out.write_value<std::int32_t>(static_cast<std::int32_t>(codec_.compression()));
  out.write_value<std::int32_t>(reference_interval_);
  out.write_value<std::uint8_t>(group_open_ ? 1 : 0);
  out.write_value(group_anchor_);
  out.write_value<std::int32_t>(group_frames_);
  out.write_value(index_.begin_id());
  out.write_value<std::int64_t>(size());
  for (std::size_t i = 0; i < index_.size(); ++i) {
    const Locator& locator = index_[i];
    out.write_value(locator.reference);
    out.write_value(locator.size);
    out.write(encoded_data(locator), locator.size);
  }
}

void FrameStore::load(BinaryFileReader& in) {
  const std::string file = in.path().string();
  if (in.read_value<std::uint64_t>() != kFrameStoreTag) {
    usage_error("{} is corrupt: no frame store where one belongs", file);
  }
  const auto frame_bytes = in.read_value<std::uint64_t>();
  const auto compression = in.read_value<std::int32_t>();
  const auto reference_interval = in.read_value<std::int32_t>();
  if (frame_bytes != codec_.frame_bytes() || compression != static_cast<std::int32_t>(codec_.compression()) ||
      reference_interval != reference_interval_) {
    usage_error("{} holds frames of {} bytes, compression {}, reference_interval {}; this store expects {}, {}, {}",
                file, frame_bytes, compression, reference_interval, codec_.frame_bytes(),
                to_string(codec_.compression()), reference_interval_);
  }
  const bool group_open = in.read_value<std::uint8_t>() != 0;
  const auto group_anchor = in.read_value<std::int64_t>();
  const auto group_frames = in.read_value<std::int32_t>();
  const auto begin_id = in.read_value<std::int64_t>();
  const auto count = in.read_value<std::int64_t>();
  if (begin_id < 0 || count < 0) usage_error("{} is corrupt: negative frame ids", file);

  clear();
  index_.reset(begin_id);
  std::vector<std::uint8_t> encoded(codec_.max_encoded_bytes());
  for (std::int64_t i = 0; i < count; ++i) {
    const auto reference = in.read_value<std::int64_t>();
    const auto size = in.read_value<std::uint32_t>();
    if (size == 0 || size > codec_.max_encoded_bytes() || reference >= begin_id + i ||
        (reference >= 0 && reference < begin_id)) {
      usage_error("{} is corrupt: frame {} has an impossible size or reference", file, begin_id + i);
    }
    // A reference is an anchor: a raw frame of this file (a decode reads frame_bytes of it).
    if (reference >= 0 && index_.at_id(reference).size != codec_.frame_bytes()) {
      usage_error("{} is corrupt: frame {} refers to frame {}, which is not stored raw", file, begin_id + i, reference);
    }
    in.read(encoded.data(), size);
    push_encoded(encoded.data(), size, reference);
  }
  if (group_open && group_anchor >= 0 && (group_anchor < begin_id || group_anchor >= begin_id + count || group_frames < 0 ||
                     index_.at_id(group_anchor).size != codec_.frame_bytes())) {
    usage_error("{} is corrupt: its open reference group names frame {}, not a raw frame it holds", file, group_anchor);
  }
  group_open_ = group_open;
  group_anchor_ = group_anchor;
  group_frames_ = group_frames;
}

}  // namespace skipframe
