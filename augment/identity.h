#pragma once
// `identity`: the stored frame as is (only scaled to [0, 1]); the network sees the full render.
#include "augment/window_augmentation.h"

namespace skipframe {

class IdentityAugmentation : public WindowAugmentation {
 public:
  explicit IdentityAugmentation(std::uint64_t seed) : WindowAugmentation("identity", 0, seed) {}
  int output_size(int input_size) const override { return input_size; }
  bool is_deterministic() const override { return true; }

 protected:
  SampleWindow random_window(int height, int width, std::mt19937_64&) const override {
    return center_window(height, width);
  }
};

}  // namespace skipframe
