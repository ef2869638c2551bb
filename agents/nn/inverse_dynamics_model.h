#pragma once
// The IDM head of the reference (lsf_idm `inverse_model`): on the concatenated critic-encoder
// features of s and s', hidden_layers x [Linear -> LayerNorm -> ReLU] of width hidden_dim, then
// Linear -> |A| and tanh (actions live in [-1, 1]). The reference has one hidden layer; the paper's
// text says two, so the depth is a setting (extra layers repeat the same block).
#include <torch/nn/modules/container/sequential.h>

namespace skipframe {

class InverseDynamicsModel : public torch::nn::Module {
 public:
  InverseDynamicsModel(int feature_dim, int action_dim, int hidden_dim, int hidden_layers);
  torch::Tensor forward(const torch::Tensor& features, const torch::Tensor& next_features);

  torch::nn::Sequential net;
};

}  // namespace skipframe
