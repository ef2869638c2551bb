#pragma once
// MlpTrunk: the state-observation trunk, `layers` Linear+ReLU layers of width `dim` (0 layers:
// the state itself). With F = 1 the state vector is already Markov, so no frame stack.
#include <torch/nn/modules/container/sequential.h>

#include "agents/nn/encoder_trunk.h"

namespace skipframe {

class MlpTrunk : public EncoderTrunk {
 public:
  MlpTrunk(int input_dim, int layers, int dim);

  torch::Tensor forward(const torch::Tensor& obs) override;
  std::int64_t output_dim() const override { return layers_ == 0 ? input_dim_ : dim_; }
  std::shared_ptr<EncoderTrunk> make_twin() const override;

 private:
  int input_dim_, layers_, dim_;
  torch::nn::Sequential net_;
};

}  // namespace skipframe
