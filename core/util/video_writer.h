#pragma once
// MP4 videos by piping raw RGB frames to the `ffmpeg` program (Debian package ffmpeg): H.264
// (libx264, yuv420p) when ffmpeg has it, MPEG-4 part 2 otherwise. SKIPFRAME_FFMPEG names another
// ffmpeg executable.
#include <cstdint>
#include <filesystem>
#include <string>

namespace skipframe {

struct VideoEncoder {
  std::string program;  // "ffmpeg" or $SKIPFRAME_FFMPEG
  std::string codec;    // "libx264" or "mpeg4"
};

// Finds ffmpeg and its best encoder once; a UsageError when ffmpeg cannot be run or has neither
// encoder (checked before a run starts, never mid-run).
VideoEncoder find_video_encoder();

class VideoWriter {
 public:
  // Starts ffmpeg writing `path` (through a temporary file beside it, renamed by finish()).
  VideoWriter(const std::filesystem::path& path, int width, int height, double fps, const VideoEncoder& encoder);
  ~VideoWriter();  // without finish(): stops ffmpeg and removes the temporary file
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // One frame as uint8 CHW planes (3 x height x width), as the renderer gives it.
  void add_frame_chw(const std::uint8_t* chw);
  // Closes the stream, waits for ffmpeg and renames the file into place; UsageError with
  // ffmpeg's last message when it failed.
  void finish();
  int frames() const { return frames_; }

 private:
  void stop();

  std::filesystem::path path_, temporary_, log_;
  int width_, height_;
  int pipe_fd_ = -1;
  int pid_ = -1;
  int frames_ = 0;
  bool failed_ = false;
  std::string interleaved_;
};

}  // namespace skipframe
