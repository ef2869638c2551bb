#pragma once
// `random_crop` (RAD): an S x S window at a uniform offset, top in [0, H - S] and left in
// [0, W - S] (both ends included, as kornia's RandomCrop draws them; RAD's numpy version excludes
// the last offset), one window per sample for all its stacked frames. Evaluation: center crop.
#include "augment/window_augmentation.h"

namespace skipframe {

class RandomCropAugmentation : public WindowAugmentation {
 public:
  RandomCropAugmentation(int output_size, std::uint64_t seed) : WindowAugmentation("random_crop", output_size, seed) {}
  bool is_deterministic() const override { return false; }

 protected:
  SampleWindow random_window(int height, int width, std::mt19937_64& rng) const override {
    const int size = output_size(height);
    SampleWindow w;
    w.top = std::uniform_int_distribution<int>(0, height - size)(rng);
    w.left = std::uniform_int_distribution<int>(0, width - size)(rng);
    w.row_max = height - 1;
    w.col_max = width - 1;
    return w;
  }
};

}  // namespace skipframe
