#include "agents/nn/mlp_trunk.h"

#include <torch/nn/modules/activation.h>

#include "agents/nn/gemm_linear.h"

namespace skipframe {

MlpTrunk::MlpTrunk(int input_dim, int layers, int dim) : input_dim_(input_dim), layers_(layers), dim_(dim) {
  for (int i = 0; i < layers; ++i) {
    net_->push_back(GemmLinear(i == 0 ? input_dim : dim, dim));
    net_->push_back(torch::nn::ReLU());
  }
  register_module("net", net_);
}

torch::Tensor MlpTrunk::forward(const torch::Tensor& obs) {
  return layers_ == 0 ? obs : net_->forward(obs);
}

std::shared_ptr<EncoderTrunk> MlpTrunk::make_twin() const {
  return std::make_shared<MlpTrunk>(input_dim_, layers_, dim_);
}

}  // namespace skipframe
