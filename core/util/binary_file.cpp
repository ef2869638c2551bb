#include "core/util/binary_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>

#include "core/util/errors.h"

namespace skipframe {
namespace {

// Large stdio buffers: a checkpoint is written in many small records and a few huge ones.
constexpr std::size_t kStreamBufferBytes = 1 << 20;

}  // namespace

BinaryFileWriter::BinaryFileWriter(const std::filesystem::path& path)
    : path_(path), temporary_(path.string() + ".tmp." + std::to_string(::getpid())) {
  file_ = std::fopen(temporary_.c_str(), "wb");
  if (file_ == nullptr) usage_error("cannot write {}: {}", temporary_.string(), std::strerror(errno));
  std::setvbuf(file_, nullptr, _IOFBF, kStreamBufferBytes);
}

BinaryFileWriter::~BinaryFileWriter() {
  if (file_ != nullptr) {
    std::fclose(file_);
    ::unlink(temporary_.c_str());
  }
}

void BinaryFileWriter::fail(const char* what) {
  const int saved = errno;
  std::fclose(file_);
  file_ = nullptr;
  ::unlink(temporary_.c_str());
  usage_error("cannot {} {}: {}", what, temporary_.string(), std::strerror(saved));
}

void BinaryFileWriter::write(const void* data, std::size_t bytes) {
  if (file_ == nullptr) throw std::logic_error("BinaryFileWriter: write after commit");
  if (bytes > 0 && std::fwrite(data, 1, bytes, file_) != bytes) fail("write");
}

void BinaryFileWriter::write_string(const std::string& text) {
  write_value<std::uint64_t>(text.size());
  write(text.data(), text.size());
}

void BinaryFileWriter::commit() {
  if (file_ == nullptr) throw std::logic_error("BinaryFileWriter: committed twice");
  if (std::fflush(file_) != 0 || ::fsync(::fileno(file_)) != 0) fail("flush");
  if (std::fclose(file_) != 0) {
    file_ = nullptr;
    ::unlink(temporary_.c_str());
    usage_error("cannot close {}: {}", temporary_.string(), std::strerror(errno));
  }
  file_ = nullptr;
  if (::rename(temporary_.c_str(), path_.c_str()) != 0) {
    const int saved = errno;
    ::unlink(temporary_.c_str());
    usage_error("cannot rename {} to {}: {}", temporary_.string(), path_.string(), std::strerror(saved));
  }
  // Make the rename itself durable.
  const std::filesystem::path directory = path_.has_parent_path() ? path_.parent_path() : ".";
  const int dir_fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
}

BinaryFileReader::BinaryFileReader(const std::filesystem::path& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "rb");
  if (file_ == nullptr) usage_error("cannot read {}: {}", path.string(), std::strerror(errno));
  std::setvbuf(file_, nullptr, _IOFBF, kStreamBufferBytes);
}

BinaryFileReader::~BinaryFileReader() {
  if (file_ != nullptr) std::fclose(file_);
}

void BinaryFileReader::read(void* data, std::size_t bytes) {
  if (bytes > 0 && std::fread(data, 1, bytes, file_) != bytes) {
    if (std::ferror(file_)) usage_error("cannot read {}: {}", path_.string(), std::strerror(errno));
    usage_error("{} is truncated: it ends before the data it describes", path_.string());
  }
}

std::string BinaryFileReader::read_string(std::size_t max_bytes) {
  const auto size = read_value<std::uint64_t>();
  if (size > max_bytes) {
    usage_error("{} is corrupt: a {}-byte string where at most {} are allowed", path_.string(), size, max_bytes);
  }
  std::string text(size, '\0');
  read(text.data(), size);
  return text;
}

}  // namespace skipframe
