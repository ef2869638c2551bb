#include "core/util/video_writer.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "core/util/errors.h"
#include "core/util/run_program.h"
#include "core/util/text_file.h"

extern char** environ;

namespace skipframe {
namespace fs = std::filesystem;
namespace {

std::string ffmpeg_program() {
  const char* program = std::getenv("SKIPFRAME_FFMPEG");
  return program != nullptr && *program != '\0' ? program : "ffmpeg";
}

std::string last_line(const std::string& text) {
  std::string line, last;
  std::istringstream in(text);
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last;
}

int wait_for(int pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return status;
}

}  // namespace

VideoEncoder find_video_encoder() {
  VideoEncoder encoder;
  encoder.program = ffmpeg_program();
  const fs::path listing =
      fs::temp_directory_path() / fmt::format("skipframe_ffmpeg_encoders_{}.txt", ::getpid());
  const ProgramOutcome outcome = run_program({encoder.program, "-hide_banner", "-encoders"}, listing);
  const std::string text = read_text_file(listing);
  std::error_code ignored;
  fs::remove(listing, ignored);
  if (!outcome.started || outcome.exit_status != 0) {
    usage_error("videos need the ffmpeg program, and '{}' cannot be run ({}); install it (apt-get install ffmpeg, "
                "as scripts/setup.sh does) or set SKIPFRAME_FFMPEG",
                encoder.program,
                outcome.started ? fmt::format("exit status {}", outcome.exit_status) : outcome.start_error);
  }
  if (text.find(" libx264 ") != std::string::npos) encoder.codec = "libx264";
  else if (text.find(" mpeg4 ") != std::string::npos) encoder.codec = "mpeg4";
  else usage_error("'{}' has neither the libx264 nor the mpeg4 encoder: it cannot write MP4 videos", encoder.program);
  return encoder;
}

VideoWriter::VideoWriter(const fs::path& path, int width, int height, double fps, const VideoEncoder& encoder)
    : path_(path), width_(width), height_(height) {
  // A dead ffmpeg must turn a write into an error, not kill the process.
  ::signal(SIGPIPE, SIG_IGN);
  temporary_ = fs::path(path.string() + fmt::format(".tmp-{}", ::getpid()));
  log_ = fs::path(path.string() + fmt::format(".log-{}", ::getpid()));
  std::vector<std::string> argv = {encoder.program, "-hide_banner", "-loglevel", "error", "-y", "-f", "rawvideo",
                                   "-pix_fmt", "rgb24", "-s", fmt::format("{}x{}", width, height), "-framerate",
                                   fmt::format("{:g}", fps), "-i", "pipe:0", "-an",
                                   // yuv420p needs even sizes
                                   "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", encoder.codec, "-threads", "1"};
  if (encoder.codec == "libx264") {
    for (const char* option : {"-preset", "veryfast", "-crf", "20"}) argv.push_back(option);
  } else {
    for (const char* option : {"-q:v", "3"}) argv.push_back(option);
  }
  for (const char* option : {"-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4"}) argv.push_back(option);
  argv.push_back(temporary_.string());

  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) usage_error("cannot start ffmpeg for {}: {}", path.string(), std::strerror(errno));
  std::vector<char*> arguments;
  for (const std::string& argument : argv) arguments.push_back(const_cast<char*>(argument.c_str()));
  arguments.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int error = posix_spawnp(&pid, argv[0].c_str(), &actions, nullptr, arguments.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[0]);
  if (error != 0) {
    ::close(fds[1]);
    usage_error("cannot start '{}' for {}: {}", encoder.program, path.string(), std::strerror(error));
  }
  pid_ = pid;
  pipe_fd_ = fds[1];
  interleaved_.resize(3u * width * height);
}

VideoWriter::~VideoWriter() {
  if (pid_ > 0) {
    stop();
    std::error_code ignored;
    fs::remove(temporary_, ignored);
  }
  std::error_code ignored;
  fs::remove(log_, ignored);
}

void VideoWriter::stop() {
  if (pipe_fd_ >= 0) ::close(pipe_fd_);
  pipe_fd_ = -1;
  if (pid_ > 0) {
    if (failed_) ::kill(pid_, SIGKILL);
    wait_for(pid_);
  }
  pid_ = -1;
}

void VideoWriter::add_frame_chw(const std::uint8_t* chw) {
  if (failed_ || pipe_fd_ < 0) return;
  const std::size_t plane = static_cast<std::size_t>(width_) * height_;
  for (std::size_t i = 0; i < plane; ++i) {
    interleaved_[3 * i] = static_cast<char>(chw[i]);
    interleaved_[3 * i + 1] = static_cast<char>(chw[plane + i]);
    interleaved_[3 * i + 2] = static_cast<char>(chw[2 * plane + i]);
  }
  std::size_t written = 0;
  while (written < interleaved_.size()) {
    const ssize_t n = ::write(pipe_fd_, interleaved_.data() + written, interleaved_.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      failed_ = true;  // reported by finish(), with ffmpeg's message
      return;
    }
    written += static_cast<std::size_t>(n);
  }
  ++frames_;
}

void VideoWriter::finish() {
  if (pid_ <= 0) return;
  ::close(pipe_fd_);
  pipe_fd_ = -1;
  const int status = wait_for(pid_);
  pid_ = -1;
  const bool ok = !failed_ && status >= 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!ok) {
    const std::string message = last_line(read_text_file(log_));
    std::error_code ignored;
    fs::remove(temporary_, ignored);
    usage_error("ffmpeg could not write {}: {}", path_.string(), message.empty() ? "no message" : message);
  }
  fs::rename(temporary_, path_);
}

}  // namespace skipframe
