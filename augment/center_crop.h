#pragma once
// `center_crop`: the middle S x S of every frame, for training as for evaluation: what the
// reference uses when use_aug is off (kornia CenterCrop(84) of the 100x100 render).
#include "augment/window_augmentation.h"

namespace skipframe {

class CenterCropAugmentation : public WindowAugmentation {
 public:
  CenterCropAugmentation(int output_size, std::uint64_t seed) : WindowAugmentation("center_crop", output_size, seed) {}
  bool is_deterministic() const override { return true; }

 protected:
  SampleWindow random_window(int height, int width, std::mt19937_64&) const override {
    return center_window(height, width);
  }
};

}  // namespace skipframe
