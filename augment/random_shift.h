#pragma once
// `random_shift` (DrQ): pad the S x S center of the frame by `pad` pixels replicating its border,
// then take an S x S window at a uniform offset in [0, 2 pad] per axis, one per sample for all its
// stacked frames. DrQ renders at S directly; from a larger render we shift the center crop, not
// the full frame, so that the padding semantics stay DrQ's. Evaluation: center crop.
#include "augment/window_augmentation.h"

namespace skipframe {

class RandomShiftAugmentation : public WindowAugmentation {
 public:
  RandomShiftAugmentation(int output_size, int pad, std::uint64_t seed)
      : WindowAugmentation("random_shift", output_size, seed), pad_(pad) {}
  bool is_deterministic() const override { return pad_ == 0; }
  int pad() const { return pad_; }

 protected:
  SampleWindow random_window(int height, int width, std::mt19937_64& rng) const override {
    SampleWindow w = center_window(height, width);
    const int size = output_size(height);
    // Replicate padding = clamping reads to the center window.
    w.row_min = w.top;
    w.row_max = w.top + size - 1;
    w.col_min = w.left;
    w.col_max = w.left + size - 1;
    w.top += std::uniform_int_distribution<int>(0, 2 * pad_)(rng) - pad_;
    w.left += std::uniform_int_distribution<int>(0, 2 * pad_)(rng) - pad_;
    return w;
  }

 private:
  int pad_;
};

}  // namespace skipframe
