#pragma once
// Output directories are never overwritten silently: a command that writes into DIR creates it, and
// refuses a DIR that already holds files unless the caller allows it explicitly.
#include <filesystem>

namespace skipframe {

// Creates `dir` (and parents). Throws a UsageError if it exists and is not an empty directory,
// unless allow_existing is true.
void prepare_output_directory(const std::filesystem::path& dir, bool allow_existing);

}  // namespace skipframe
