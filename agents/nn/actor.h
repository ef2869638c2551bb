#pragma once
// Actor: its own encoder head on the critic's (detached) trunk features, then an MLP
// feature -> hidden -> hidden -> 2|A| giving mu and the bounded log-std. The reference actor has
// an encoder whose convs are tied to the critic's; its projector (FC + LayerNorm) is its own and
// is trained by the actor loss (the detach sits between the convs and the projector).
#include <torch/nn/modules/container/sequential.h>

#include <memory>
#include <utility>

#include "agents/nn/encoder.h"

namespace skipframe {

class Actor : public torch::nn::Module {
 public:
  Actor(std::int64_t trunk_dim, int feature_dim, bool encoder_tanh, int hidden_dim, int action_dim,
        double log_std_min, double log_std_max);

  // (mu, log_std) for trunk features [B, trunk_dim]; log_std in [log_std_min, log_std_max].
  std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& trunk_features);

  std::shared_ptr<EncoderHead> head;
  torch::nn::Sequential mlp;

 private:
  double log_std_min_, log_std_max_;
};

}  // namespace skipframe
