#pragma once
// Output directories are never overwritten silently: a command that writes into DIR creates it, and
// refuses a DIR that already holds files unless the caller allows it explicitly.
#include <filesystem>
#include <string>

namespace skipframe {

// Creates `dir` (and parents). Throws a UsageError if it exists and is not an empty directory,
// unless allow_existing is true.
void prepare_output_directory(const std::filesystem::path& dir, bool allow_existing);

enum class MissingFolder { refuse, create };

// Refuses, naming `flag`, an output file that cannot be written: its folder missing (or, with
// MissingFolder::create, impossible to create), not writable (/proc, a read-only mount), or the
// file itself a directory. Checked before the work that produces it starts.
void check_writable_output(const std::filesystem::path& file, const std::string& flag, MissingFolder missing);

}  // namespace skipframe
