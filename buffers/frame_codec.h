#pragma once
// FrameCodec: lossless compression of one frame, optionally against a reference frame.
//
// Rendered DMC frames compress poorly on their own (zstd: 1.4-1.7x at 100x100, because the
// skybox's random stars and the floor's anti-aliased grid leave few repeats inside one frame) but
// well against a recent frame of the same episode, which shares the background and most of the
// bodies: 3.7-26x with zstd (docs/benchmarks.md, "Frame compression", has the measurements). So a
// frame may be encoded with a reference frame as history (zstd's raw-content prefix, lz4's
// dictionary), and decoding then needs that same reference, raw. The FrameStore picks them.
//
// One codec owns its compression and decompression contexts and reuses them: encode and decode
// allocate nothing. It is not thread-safe.
#include <cstddef>
#include <cstdint>
#include <string>

namespace skipframe {

enum class FrameCompression { None, Lz4, Zstd };

const char* to_string(FrameCompression compression);
// "none" | "lz4" | "zstd"; anything else is a UsageError naming `key`.
FrameCompression parse_frame_compression(const std::string& text, const std::string& key = "compression");

class FrameCodec {
 public:
  FrameCodec(FrameCompression compression, std::size_t frame_bytes);
  ~FrameCodec();
  FrameCodec(const FrameCodec&) = delete;
  FrameCodec& operator=(const FrameCodec&) = delete;
  FrameCodec(FrameCodec&& other) noexcept;
  FrameCodec& operator=(FrameCodec&& other) noexcept;

  FrameCompression compression() const { return compression_; }
  std::size_t frame_bytes() const { return frame_bytes_; }
  // The most bytes encode() writes.
  std::size_t max_encoded_bytes() const { return max_encoded_bytes_; }

  // Whether `frame` may serve as a reference. zstd reads a history that starts with its
  // dictionary magic number as a formatted dictionary, so such a frame is never used as one.
  bool can_reference(const std::uint8_t* frame) const;

  // Writes the encoding of `frame` to `out` and returns its size. `reference` is a raw frame of
  // the same size or nullptr. A result of frame_bytes() means `out` holds the frame raw: the
  // encoding would not have been smaller (always so for FrameCompression::None).
  std::size_t encode(const std::uint8_t* frame, const std::uint8_t* reference, std::uint8_t* out);

  // Inverse of encode(), given the same reference. Throws std::runtime_error on corrupt input.
  void decode(const std::uint8_t* encoded, std::size_t encoded_bytes, const std::uint8_t* reference,
              std::uint8_t* frame);

 private:
  void free_contexts();

  FrameCompression compression_;
  std::size_t frame_bytes_;
  std::size_t max_encoded_bytes_;
  void* compress_context_ = nullptr;    // ZSTD_CCtx or LZ4_stream_t
  void* decompress_context_ = nullptr;  // ZSTD_DCtx (lz4 needs none)
};

}  // namespace skipframe
