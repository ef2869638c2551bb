#pragma once
// ConvTrunk: the SAC-AE/CURL/RAD/lsf_idm pixel trunk, `layers` 3x3 convolutions of `filters`
// channels, the first with stride 2, each followed by ReLU; 84x84 inputs give 32x35x35.
//
// With channels_last the convolutions run NHWC (oneDNN's fast path here) and the output is
// flattened in (h, w, c) order instead of the reference's (c, h, w): a fixed permutation of the
// following Linear's input columns, which the orthogonal init does not see (docs/agents.md).
#include <torch/nn/modules/conv.h>

#include <vector>

#include "agents/nn/encoder_trunk.h"

namespace skipframe {

class ConvTrunk : public EncoderTrunk {
 public:
  ConvTrunk(int in_channels, int image_size, int layers, int filters, bool channels_last);

  torch::Tensor forward(const torch::Tensor& obs) override;
  std::int64_t output_dim() const override;
  std::shared_ptr<EncoderTrunk> make_twin() const override;

  int output_size() const { return output_size_; }  // spatial size of the last feature map
  const std::vector<torch::nn::Conv2d>& convs() const { return convs_; }

 private:
  int in_channels_, image_size_, layers_, filters_;
  bool channels_last_;
  int output_size_;
  std::vector<torch::nn::Conv2d> convs_;
};

}  // namespace skipframe
