#include "agents/nn/actor.h"

#include <torch/nn/modules/activation.h>

#include "agents/nn/gemm_linear.h"
#include "agents/nn/tanh_gaussian.h"

namespace skipframe {

Actor::Actor(std::int64_t trunk_dim, int feature_dim, bool encoder_tanh, int hidden_dim, int action_dim,
             double log_std_min, double log_std_max)
    : log_std_min_(log_std_min), log_std_max_(log_std_max) {
  head = register_module("head", std::make_shared<EncoderHead>(trunk_dim, feature_dim, encoder_tanh));
  mlp = register_module("mlp", torch::nn::Sequential(GemmLinear(feature_dim, hidden_dim), torch::nn::ReLU(),
                                                     GemmLinear(hidden_dim, hidden_dim), torch::nn::ReLU(),
                                                     GemmLinear(hidden_dim, 2 * action_dim)));
}

std::pair<torch::Tensor, torch::Tensor> Actor::forward(const torch::Tensor& trunk_features) {
  const auto chunks = mlp->forward(head->forward(trunk_features)).chunk(2, /*dim=*/-1);
  return {chunks[0], bound_log_std(chunks[1], log_std_min_, log_std_max_)};
}

}  // namespace skipframe
