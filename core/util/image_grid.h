#pragma once
// Image helpers for looking at frames: channel-plane (CHW) to interleaved RGB, and contact sheets.
#include <cstdint>
#include <vector>

namespace skipframe {

// 3 x H x W planes to H x W x 3 interleaved rows.
std::vector<std::uint8_t> planes_to_rgb(const std::uint8_t* chw, int height, int width);

// Tiles equally sized CHW frames into one RGB image with `columns` per row and a 2-pixel black
// gap; *sheet_width and *sheet_height receive its size.
std::vector<std::uint8_t> contact_sheet(const std::vector<std::vector<std::uint8_t>>& chw_frames, int height,
                                        int width, int columns, int* sheet_width, int* sheet_height);

}  // namespace skipframe
