#pragma once
// Adam with its whole update in one pass over each parameter.
//
// LibTorch 1.13's torch::optim::Adam runs its update as eight separate tensor operations per
// parameter (two mul_, add_, addcmul_, sqrt, div, add_, addcdiv_), each a full pass over
// memory. From states, where the agents are 1024-wide MLPs, those passes were about a fifth of a
// critic update on the profile (`skipframe bench update --profile`). FusedAdam reads the gradient
// and the two moments once and writes the moments and the parameter once.
//
// It is a torch::optim::Adam: the same options, the same per-parameter state (AdamParamState,
// keyed as LibTorch keys it) and so the same checkpoints, which either class loads. The result
// equals LibTorch's up to float rounding (LibTorch's vector kernels use fused multiply-adds).
// Anything the fused pass does not cover (amsgrad, weight decay, non-float32, non-contiguous or
// non-CPU tensors, sparse gradients, a closure) takes LibTorch's own step, as does every step
// when SKIPFRAME_ADAM=torch, which is how the difference is measured.
#include <torch/optim/adam.h>

#include <vector>

#include "agents/nn/adam_backend.h"

namespace skipframe {

class FusedAdam : public torch::optim::Adam {
 public:
  FusedAdam(std::vector<torch::Tensor> params, torch::optim::AdamOptions options)
      : torch::optim::Adam(std::move(params), options) {}

  torch::Tensor step(LossClosure closure = nullptr) override;
};

}  // namespace skipframe
