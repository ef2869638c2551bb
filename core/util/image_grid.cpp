#include "core/util/image_grid.h"

#include <algorithm>

namespace skipframe {

std::vector<std::uint8_t> planes_to_rgb(const std::uint8_t* chw, int height, int width) {
  const std::size_t plane = static_cast<std::size_t>(height) * width;
  std::vector<std::uint8_t> rgb(3 * plane);
  for (std::size_t i = 0; i < plane; ++i) {
    rgb[3 * i] = chw[i];
    rgb[3 * i + 1] = chw[plane + i];
    rgb[3 * i + 2] = chw[2 * plane + i];
  }
  return rgb;
}

std::vector<std::uint8_t> contact_sheet(const std::vector<std::vector<std::uint8_t>>& chw_frames, int height,
                                        int width, int columns, int* sheet_width, int* sheet_height) {
  constexpr int gap = 2;
  const int count = static_cast<int>(chw_frames.size());
  columns = std::max(1, std::min(columns, count));
  const int rows = (count + columns - 1) / columns;
  *sheet_width = columns * width + (columns - 1) * gap;
  *sheet_height = rows * height + (rows - 1) * gap;
  std::vector<std::uint8_t> sheet(static_cast<std::size_t>(*sheet_width) * *sheet_height * 3, 0);
  for (int index = 0; index < count; ++index) {
    const std::vector<std::uint8_t> rgb = planes_to_rgb(chw_frames[index].data(), height, width);
    const int top = (index / columns) * (height + gap);
    const int left = (index % columns) * (width + gap);
    for (int row = 0; row < height; ++row) {
      std::copy_n(rgb.data() + static_cast<std::size_t>(row) * width * 3, width * 3,
                  sheet.data() + (static_cast<std::size_t>(top + row) * *sheet_width + left) * 3);
    }
  }
  return sheet;
}

}  // namespace skipframe
