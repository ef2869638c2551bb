#pragma once
// Critic: an Encoder (trunk + head, trained by the critic loss) and two Q MLPs
// (feature + |A|) -> hidden -> hidden -> 1 (clipped double Q). The target critic is a second
// Critic with its own trunk, moved by EMA.
#include <torch/nn/modules/container/sequential.h>

#include <memory>
#include <utility>

#include "agents/nn/encoder.h"

namespace skipframe {

class QFunction : public torch::nn::Module {
 public:
  QFunction(int feature_dim, int action_dim, int hidden_dim);
  torch::Tensor forward(const torch::Tensor& features, const torch::Tensor& action);

  torch::nn::Sequential mlp;
};

class Critic : public torch::nn::Module {
 public:
  Critic(std::shared_ptr<Encoder> encoder, int feature_dim, int action_dim, int hidden_dim);

  // (Q1, Q2), each [B, 1], for encoder features [B, feature_dim].
  std::pair<torch::Tensor, torch::Tensor> q(const torch::Tensor& features, const torch::Tensor& action) {
    return {q1->forward(features, action), q2->forward(features, action)};
  }

  std::shared_ptr<Encoder> encoder;
  std::shared_ptr<QFunction> q1, q2;
};

}  // namespace skipframe
