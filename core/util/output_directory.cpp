#include "core/util/output_directory.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/util/errors.h"

namespace skipframe {

void prepare_output_directory(const std::filesystem::path& dir, bool allow_existing) {
  std::error_code error;
  if (std::filesystem::exists(dir, error)) {
    if (!std::filesystem::is_directory(dir, error)) usage_error("--out {} exists and is not a directory", dir.string());
    // A lone .lock is what a run that failed before writing anything leaves: the directory is free.
    const bool only_lock = std::filesystem::exists(dir / ".lock", error) &&
                           std::distance(std::filesystem::directory_iterator(dir, error), std::filesystem::directory_iterator()) == 1;
    if (!allow_existing && !std::filesystem::is_empty(dir, error) && !only_lock) {
      usage_error("--out {} already holds files; choose another directory (nothing was overwritten)", dir.string());
    }
    return;
  }
  std::filesystem::create_directories(dir, error);
  if (error) usage_error("cannot create --out {}: {}", dir.string(), error.message());
}

void check_writable_output(const std::filesystem::path& file, const std::string& flag, MissingFolder missing) {
  std::error_code error;
  if (std::filesystem::is_directory(file, error)) usage_error("{} {} is a directory; name a file", flag, file.string());
  const std::filesystem::path folder = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(folder, error)) {
    if (missing == MissingFolder::refuse) {
      usage_error("{} {}: the folder {} does not exist", flag, file.string(), folder.string());
    }
    std::filesystem::create_directories(folder, error);
    if (error) usage_error("{} {}: cannot create the folder {}: {}", flag, file.string(), folder.string(), error.message());
  }
  if (::access(folder.c_str(), W_OK) != 0) {
    usage_error("{} {}: cannot write into {}: {}", flag, file.string(), folder.string(), std::strerror(errno));
  }
  // /proc and /sys accept the access() check for root but no new files.
  const std::string absolute = std::filesystem::absolute(folder, error).lexically_normal().string();
  for (const char* pseudo : {"/proc", "/sys"}) {
    const std::string prefix(pseudo);
    if (absolute == prefix || absolute.rfind(prefix + "/", 0) == 0) {
      usage_error("{} {}: {} is not a file system files can be written to", flag, file.string(), folder.string());
    }
  }
}

}  // namespace skipframe
