#pragma once
// WindowAugmentation: the augmentations that are a per-sample window into the stored frame
// (identity, center_crop, random_crop, random_shift): output pixel (y, x) reads input
// (clamp(top + y), clamp(left + x)). One window per sample serves all its stacked frames, and
// obs and next_obs get independent windows, as the reference's kornia RandomCrop does. Crop,
// convert and scale are one fused gather (gather_windows), parallel over samples.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "augment/augmentation.h"

namespace skipframe {

// Output (y, x) of a sample reads input row clamp(top + y, row_min, row_max), column likewise.
struct SampleWindow {
  int top = 0;
  int left = 0;
  int row_min = 0, row_max = 0;
  int col_min = 0, col_max = 0;
};

class WindowAugmentation : public Augmentation {
 public:
  WindowAugmentation(std::string name, int output_size, std::uint64_t seed);

  std::string name() const override { return name_; }
  int output_size(int input_size) const override { return output_size_; }

  torch::Tensor augment_pair(const std::uint8_t* first, const std::uint8_t* second, int count, int channels,
                             int height, int width, const torch::Device& device) override;
  // The center window.
  torch::Tensor evaluate_pair(const std::uint8_t* first, const std::uint8_t* second, int count, int channels,
                              int height, int width, const torch::Device& device) const override;

  // The windows the next augment() call would use (advances the generator): for tests.
  std::vector<SampleWindow> draw_windows(int count, int height, int width);

  std::string rng_state() const override;
  void set_rng_state(const std::string& state) override;

 protected:
  virtual SampleWindow random_window(int height, int width, std::mt19937_64& rng) const = 0;
  virtual SampleWindow center_window(int height, int width) const;
  // Refuses frames smaller than the output (UsageError naming the sizes).
  void check_input(int height, int width) const;
  std::mt19937_64& rng() { return rng_; }

 private:
  std::string name_;
  int output_size_;
  std::mt19937_64 rng_;
};

// Gathers each sample's window (samples[n] points at one uint8 [C, H, W] observation) into float
// [N, C, S, S] on `device`, scaled by 1/255, NHWC in memory when `channels_last`. Parallel over
// samples on the CPU side.
torch::Tensor gather_windows(const std::vector<const std::uint8_t*>& samples, int channels, int height, int width,
                             const std::vector<SampleWindow>& windows, int output_size, const torch::Device& device,
                             bool channels_last = false);

// Pointers to the `count` consecutive [C, H, W] samples of a batch array, appended to `out`.
void append_sample_pointers(const std::uint8_t* pixels, int count, int channels, int height, int width,
                            std::vector<const std::uint8_t*>& out);

}  // namespace skipframe
