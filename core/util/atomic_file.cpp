#include "core/util/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/util/checked_write.h"
#include "core/util/errors.h"

namespace skipframe {

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  const std::filesystem::path temporary = path.string() + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) usage_error("cannot write {}: {}", path.string(), std::strerror(errno));
  try {
    write_all(fd, content, path);
    sync_fd(fd, path);
  } catch (const UsageError&) {
    ::close(fd);
    ::unlink(temporary.c_str());
    throw;
  }
  if (::close(fd) != 0) {
    const int saved = errno;
    ::unlink(temporary.c_str());
    usage_error("cannot write {}: {}", path.string(), std::strerror(saved));
  }
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    const int saved = errno;
    ::unlink(temporary.c_str());
    usage_error("cannot rename {} to {}: {}", temporary.string(), path.string(), std::strerror(saved));
  }
  // Make the rename itself durable.
  sync_directory(path.parent_path());
}

}  // namespace skipframe
