#pragma once
// Reading a small text file whole (configs, manifests, logs a child process wrote).
#include <filesystem>
#include <string>

namespace skipframe {

// The file's bytes; empty when it is missing or unreadable (callers that must tell the two apart
// check existence first, or parse and report what they expected).
std::string read_text_file(const std::filesystem::path& path);

}  // namespace skipframe
