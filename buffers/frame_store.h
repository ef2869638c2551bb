#pragma once
// FrameStore: every stored frame exactly once, addressed by a frame id that counts up from 0,
// dropped oldest-first when the replay store no longer needs it.
//
// Frames are byte strings of one fixed size: uint8 CHW pixels, or a float32 state vector. They are
// packed, encoded by a FrameCodec, into large memory blocks that are mapped and unmapped whole, so
// that storing 10^6 frames costs no per-frame allocation and dropping old ones returns memory
// without fragmenting the heap.
//
// Reference groups. With compression on and reference_interval = G > 0, frames are grouped: each
// episode starts a group, and so does every G-th frame of it. The group's first frame (its anchor)
// is stored raw; every other frame of the group is encoded against the anchor, so decoding any
// frame takes one decode plus a pointer to a raw frame, never a chain. An anchor is kept while any
// later frame of its group is (so release_before may keep up to G - 1 more frames than asked),
// and the anchor of the group still being appended to is always kept.
#include <cstddef>
#include <cstdint>
#include <memory>

#include "buffers/fifo_ring.h"
#include "buffers/frame_codec.h"

namespace skipframe {

class BinaryFileReader;
class BinaryFileWriter;

class FrameStore {
 public:
  FrameStore(std::size_t frame_bytes, FrameCompression compression, int reference_interval);

  // Appends one frame of frame_bytes() bytes and returns its id. `starts_episode` starts a new
  // reference group: frames of another episode make poor references.
  std::int64_t append(const std::uint8_t* frame, bool starts_episode);

  // Decodes live frame `id` into `out` (frame_bytes() bytes). Allocates nothing.
  void read(std::int64_t id, std::uint8_t* out);

  // Asks the CPU to start loading what read(id) will touch (the encoding and its reference), so
  // that a sampler can overlap the memory latency of the next transition with this one's decode.
  void prefetch(std::int64_t id) const;

  // Declares the frames before `id` unneeded; they are dropped unless a kept frame references
  // them (see the group rule above).
  void release_before(std::int64_t id);
  // Drops every frame; ids start again at 0.
  void clear();

  std::int64_t begin_id() const { return index_.begin_id(); }  // oldest live frame
  std::int64_t end_id() const { return index_.end_id(); }      // id of the next frame appended
  std::int64_t size() const { return static_cast<std::int64_t>(index_.size()); }
  std::size_t frame_bytes() const { return codec_.frame_bytes(); }
  FrameCompression compression() const { return codec_.compression(); }
  int reference_interval() const { return reference_interval_; }

  // Bytes of the live frames' encodings (anchors and incompressible frames count raw).
  std::int64_t payload_bytes() const { return payload_bytes_; }
  // Memory held: the mapped blocks plus the frame index.
  std::int64_t allocated_bytes() const;

  // Checkpoints: the live frames as stored (encoded, not re-encoded) and the group state.
  void save(BinaryFileWriter& out) const;
  void load(BinaryFileReader& in);

 private:
  // One anonymous mapping; munmap'd when destroyed, so dropped frames give memory back at once.
  class Block {
   public:
    Block() = default;
    explicit Block(std::size_t bytes);
    Block(Block&& other) noexcept;
    Block& operator=(Block&& other) noexcept;
    ~Block();
    std::uint8_t* data() const { return data_; }

   private:
    std::uint8_t* data_ = nullptr;
    std::size_t bytes_ = 0;
  };

  struct Locator {
    std::int64_t reference = -1;  // id of the anchor this frame was encoded against; -1: none
    std::int64_t block = 0;       // global id of the block holding the encoding
    std::uint32_t offset = 0;
    std::uint32_t size = 0;       // == frame_bytes: stored raw
  };

  // Room for `bytes` more in the newest block, mapping a new one when needed.
  std::uint8_t* reserve_space(std::size_t bytes);
  const std::uint8_t* encoded_data(const Locator& locator) const;
  std::int64_t push_encoded(const std::uint8_t* encoded, std::uint32_t size, std::int64_t reference);

  FrameCodec codec_;
  int reference_interval_;
  std::size_t block_bytes_;
  FifoRing<Locator> index_;
  FifoRing<Block> blocks_;
  std::size_t block_used_ = 0;  // bytes used in blocks_.back()
  std::int64_t payload_bytes_ = 0;
  // The group being appended to.
  bool group_open_ = false;
  std::int64_t group_anchor_ = -1;  // -1: the group's frames have no reference
  int group_frames_ = 0;
};

}  // namespace skipframe
