#pragma once
// The Augmentation seam: maps a uint8 observation batch (TransitionBatch layout [N, F*3, H, W],
// frames oldest first) to the float tensor the networks see, [N, F*3, S, S] (x / 255, as the
// reference encoder scales) on the agent's device: augment() for training, with fresh draws,
// evaluate() for acting, evaluation and IDM inference. The agent applies the same object to D1
// and D2 batches; obs and next_obs get independent draws.
//
// The shipped strategies: identity, center_crop, random_crop (RAD), random_shift (DrQ) are
// per-sample windows into the frame (augment/window_augmentation.h, one fused gather); cutout
// (augment/cutout.cpp) erases a box after the center window. A new one is one file with one
// registration line (augment/augmentation_registry.h).
#include <torch/types.h>

#include <cstdint>
#include <string>

namespace skipframe {

class Augmentation {
 public:
  virtual ~Augmentation() = default;

  virtual std::string name() const = 0;
  // Network input size for frames of `input_size` (square outputs).
  virtual int output_size(int input_size) const = 0;
  // True when augment() is evaluate() itself (no randomness): then the training forward of a
  // batch is also the forward that pseudo-action inference needs.
  virtual bool is_deterministic() const = 0;

  // obs and next_obs of one batch into one [2 count, C, S, S] tensor (obs rows first), drawing
  // for the obs rows and then for the next_obs rows, exactly as augment(obs) then
  // augment(next_obs) would; `second` may be null (count rows only).
  virtual torch::Tensor augment_pair(const std::uint8_t* first, const std::uint8_t* second, int count, int channels,
                                     int height, int width, const torch::Device& device) = 0;
  virtual torch::Tensor evaluate_pair(const std::uint8_t* first, const std::uint8_t* second, int count, int channels,
                                      int height, int width, const torch::Device& device) const = 0;

  torch::Tensor augment(const std::uint8_t* pixels, int count, int channels, int height, int width,
                        const torch::Device& device) {
    return augment_pair(pixels, nullptr, count, channels, height, width, device);
  }
  torch::Tensor evaluate(const std::uint8_t* pixels, int count, int channels, int height, int width,
                         const torch::Device& device) const {
    return evaluate_pair(pixels, nullptr, count, channels, height, width, device);
  }

  // Generator state, for checkpoints.
  virtual std::string rng_state() const = 0;
  virtual void set_rng_state(const std::string& state) = 0;

  // Return NHWC memory (a channels-last tensor, still indexed [N, C, S, S]): what channels-last
  // convolutions read, so that one conversion per batch serves all the encoder passes over it.
  void set_channels_last(bool channels_last) { channels_last_ = channels_last; }
  bool channels_last() const { return channels_last_; }

 private:
  bool channels_last_ = false;
};

}  // namespace skipframe
