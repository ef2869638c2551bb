#include "agents/nn/inverse_dynamics_model.h"

#include <torch/nn/modules/activation.h>
#include <torch/nn/modules/normalization.h>

#include "agents/nn/gemm_linear.h"

namespace skipframe {

InverseDynamicsModel::InverseDynamicsModel(int feature_dim, int action_dim, int hidden_dim, int hidden_layers) {
  for (int i = 0; i < hidden_layers; ++i) {
    net->push_back(GemmLinear(i == 0 ? 2 * feature_dim : hidden_dim, hidden_dim));
    net->push_back(torch::nn::LayerNorm(torch::nn::LayerNormOptions({hidden_dim})));
    net->push_back(torch::nn::ReLU());
  }
  net->push_back(GemmLinear(hidden_dim, action_dim));
  net->push_back(torch::nn::Tanh());
  register_module("net", net);
}

torch::Tensor InverseDynamicsModel::forward(const torch::Tensor& features, const torch::Tensor& next_features) {
  return net->forward(torch::cat({features, next_features}, /*dim=*/1));
}

}  // namespace skipframe
