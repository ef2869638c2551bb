#pragma once
// Writes that never leave a half-written file behind: the content goes to a temporary file in the
// same directory, is fsync'd, and is renamed over the target (rename is atomic on POSIX).
#include <filesystem>
#include <string_view>

namespace skipframe {

void write_file_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace skipframe
