#pragma once
// The Augmentation seam: maps a uint8 observation batch (TransitionBatch layout [N, F*3, H, W],
// frames oldest first) to the float tensor the networks see, [N, F*3, S, S] in [0, 1] (x / 255, as
// the reference encoder scales) on the agent's device.
//
// Every strategy here is a per-sample window into the stored frame: output pixel (y, x) reads
// input (clamp(top + y), clamp(left + x)). One window per sample serves all its stacked frames, and
// obs and next_obs get independent windows (two augment() calls), as the reference's kornia
// RandomCrop does. The agent applies the same object to D1 and D2 batches.
#include <torch/types.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace skipframe {

// Output (y, x) of a sample reads input row clamp(top + y, row_min, row_max), column likewise.
struct SampleWindow {
  int top = 0;
  int left = 0;
  int row_min = 0, row_max = 0;
  int col_min = 0, col_max = 0;
};

class Augmentation {
 public:
  Augmentation(std::string name, int output_size, std::uint64_t seed);
  virtual ~Augmentation() = default;

  const std::string& name() const { return name_; }
  // Network input size for frames of `input_size` (square crops; identity keeps the input size).
  virtual int output_size(int input_size) const { return output_size_; }
  // True when augment() is the evaluation transform itself (no randomness): then the training
  // forward of a batch is also the forward that pseudo-action inference needs.
  virtual bool is_deterministic() const = 0;

  // Training transform, fresh draws per sample.
  torch::Tensor augment(const std::uint8_t* pixels, int count, int channels, int height, int width,
                        const torch::Device& device);
  // Evaluation transform: the center window (acting, evaluation, IDM inference).
  torch::Tensor center(const std::uint8_t* pixels, int count, int channels, int height, int width,
                       const torch::Device& device) const;

  // obs and next_obs of one batch into one [2 count, C, S, S] tensor (obs rows first), drawing the
  // obs windows and then the next_obs windows, exactly as augment(obs) then augment(next_obs)
  // would: one encoder forward can then take both halves.
  torch::Tensor augment_pair(const std::uint8_t* first, const std::uint8_t* second, int count, int channels,
                             int height, int width, const torch::Device& device);
  torch::Tensor center_pair(const std::uint8_t* first, const std::uint8_t* second, int count, int channels,
                            int height, int width, const torch::Device& device) const;

  // The windows the next augment() call would use (advances the generator): for tests.
  std::vector<SampleWindow> draw_windows(int count, int height, int width);

  // Generator state, for checkpoints.
  std::string rng_state() const;
  void set_rng_state(const std::string& state);

  // Return NHWC memory (a channels-last tensor, still indexed [N, C, S, S]): what channels-last
  // convolutions read, so that one conversion per batch serves all the encoder passes over it.
  void set_channels_last(bool channels_last) { channels_last_ = channels_last; }
  bool channels_last() const { return channels_last_; }

 protected:
  virtual SampleWindow random_window(int height, int width, std::mt19937_64& rng) const = 0;
  virtual SampleWindow center_window(int height, int width) const;
  // Refuses frames smaller than the output (UsageError naming the sizes).
  void check_input(int height, int width) const;

 private:
  std::string name_;
  int output_size_;
  bool channels_last_ = false;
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
