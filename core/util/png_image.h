#pragma once
// PNG output of RGB frames (libpng), written atomically.
#include <cstdint>
#include <filesystem>
#include <vector>

namespace skipframe {

// rgb: height rows of width pixels, 3 bytes each, row 0 at the top.
void write_png(const std::filesystem::path& path, const std::uint8_t* rgb, int width, int height);

// Reads an 8-bit RGB PNG back (for tests and tools). Returns the pixels, row 0 at the top.
std::vector<std::uint8_t> read_png(const std::filesystem::path& path, int* width, int* height);

}  // namespace skipframe
