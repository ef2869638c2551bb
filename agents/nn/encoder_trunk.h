#pragma once
// EncoderTrunk: the part of the encoder that the actor and the critic share (the reference ties
// the actor's conv weights to the critic's). Its output is flat, [B, output_dim()]. The conv trunk
// serves pixels, the MLP trunk states.
#include <torch/nn/module.h>
#include <torch/types.h>

#include <memory>

namespace skipframe {

class EncoderTrunk : public torch::nn::Module {
 public:
  // obs: float [B, C, S, S] in [0, 1] (pixels) or [B, state_dim] (states).
  virtual torch::Tensor forward(const torch::Tensor& obs) = 0;
  virtual std::int64_t output_dim() const = 0;
  // A trunk of the same shape with fresh parameters (the target encoder's).
  virtual std::shared_ptr<EncoderTrunk> make_twin() const = 0;
};

}  // namespace skipframe
