#include "core/util/output_directory.h"

#include "core/util/errors.h"

namespace skipframe {

void prepare_output_directory(const std::filesystem::path& dir, bool allow_existing) {
  std::error_code error;
  if (std::filesystem::exists(dir, error)) {
    if (!std::filesystem::is_directory(dir, error)) usage_error("--out {} exists and is not a directory", dir.string());
    if (!allow_existing && !std::filesystem::is_empty(dir, error)) {
      usage_error("--out {} already holds files; choose another directory (nothing was overwritten)", dir.string());
    }
    return;
  }
  std::filesystem::create_directories(dir, error);
  if (error) usage_error("cannot create --out {}: {}", dir.string(), error.message());
}

}  // namespace skipframe
