#include "agents/nn/encoder.h"

#include "agents/nn/gemm_linear.h"

namespace skipframe {

EncoderHead::EncoderHead(std::int64_t input_dim, int feature_dim, bool apply_tanh) : tanh_(apply_tanh) {
  fc = register_module("fc", GemmLinear(input_dim, feature_dim));
  ln = register_module("ln", torch::nn::LayerNorm(torch::nn::LayerNormOptions({feature_dim})));
}

torch::Tensor EncoderHead::forward(const torch::Tensor& trunk_features) {
  torch::Tensor z = ln->forward(fc->forward(trunk_features));
  return tanh_ ? torch::tanh(z) : z;
}

Encoder::Encoder(std::shared_ptr<EncoderTrunk> trunk_in, int feature_dim, bool apply_tanh)
    : feature_dim_(feature_dim), tanh_(apply_tanh) {
  trunk = register_module("trunk", std::move(trunk_in));
  head = register_module("head", std::make_shared<EncoderHead>(trunk->output_dim(), feature_dim, apply_tanh));
}

std::shared_ptr<Encoder> Encoder::make_twin() const {
  return std::make_shared<Encoder>(trunk->make_twin(), feature_dim_, tanh_);
}

}  // namespace skipframe
