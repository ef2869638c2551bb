#pragma once
// Encoder = shared trunk + per-network head. The head is the reference's projector: Linear to
// feature_dim, LayerNorm, and tanh only when asked (output_logits=True in lsf_idm, CURL and RAD:
// no tanh; SAC-AE and DrQ apply it). The critic and its target own an Encoder; the actor owns only
// a head and reads the critic's trunk, detached.
#include <torch/nn/modules/normalization.h>

#include <memory>

#include "agents/nn/gemm_linear.h"
#include "agents/nn/encoder_trunk.h"

namespace skipframe {

class EncoderHead : public torch::nn::Module {
 public:
  EncoderHead(std::int64_t input_dim, int feature_dim, bool apply_tanh);
  torch::Tensor forward(const torch::Tensor& trunk_features);

  GemmLinear fc{nullptr};
  torch::nn::LayerNorm ln{nullptr};

 private:
  bool tanh_;
};

class Encoder : public torch::nn::Module {
 public:
  Encoder(std::shared_ptr<EncoderTrunk> trunk, int feature_dim, bool apply_tanh);
  torch::Tensor forward(const torch::Tensor& obs) { return head->forward(trunk->forward(obs)); }
  // Same shapes, fresh parameters (for the target encoder).
  std::shared_ptr<Encoder> make_twin() const;

  std::shared_ptr<EncoderTrunk> trunk;
  std::shared_ptr<EncoderHead> head;

 private:
  int feature_dim_;
  bool tanh_;
};

}  // namespace skipframe
