#pragma once
// Augmentations by name: identity, center_crop, random_crop, random_shift. A new one is one class
// (a window rule, augment/augmentation.h) plus one line in augmentation_registry.cpp. This header
// is torch-free; include augment/augmentation.h to use the result.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace skipframe {

class Augmentation;

struct AugmentationOptions {
  int output_size = 84;  // crop size (identity keeps the input size)
  int shift_pad = 4;     // random_shift's padding (DrQ)
  std::uint64_t seed = 1;
};

std::vector<std::string> augmentation_names();
// UsageError listing the known names when `name` is not one.
std::unique_ptr<Augmentation> make_augmentation(const std::string& name, const AugmentationOptions& options);

}  // namespace skipframe
