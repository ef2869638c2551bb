#include "agents/nn/critic.h"

#include <torch/nn/modules/activation.h>

#include "agents/nn/gemm_linear.h"

namespace skipframe {

QFunction::QFunction(int feature_dim, int action_dim, int hidden_dim) {
  mlp = register_module("mlp", torch::nn::Sequential(GemmLinear(feature_dim + action_dim, hidden_dim),
                                                     torch::nn::ReLU(), GemmLinear(hidden_dim, hidden_dim),
                                                     torch::nn::ReLU(), GemmLinear(hidden_dim, 1)));
}

torch::Tensor QFunction::forward(const torch::Tensor& features, const torch::Tensor& action) {
  return mlp->forward(torch::cat({features, action}, /*dim=*/1));
}

Critic::Critic(std::shared_ptr<Encoder> encoder_in, int feature_dim, int action_dim, int hidden_dim) {
  encoder = register_module("encoder", std::move(encoder_in));
  q1 = register_module("q1", std::make_shared<QFunction>(feature_dim, action_dim, hidden_dim));
  q2 = register_module("q2", std::make_shared<QFunction>(feature_dim, action_dim, hidden_dim));
}

}  // namespace skipframe
