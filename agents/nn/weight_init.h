#pragma once
// The reference weight initialisation (lsf_idm / SAC-AE `weight_init`): orthogonal Linear weights,
// delta-orthogonal convolutions (all taps zero but the center one, which is orthogonal with ReLU
// gain sqrt(2); Xiao et al. 2018), zero biases. LayerNorm keeps its default (1, 0). The draws use
// an explicit generator so that a seed fixes the networks.
#include <ATen/core/Generator.h>
#include <torch/nn/module.h>
#include <torch/types.h>

namespace skipframe {

// Fills `matrix` (a [rows, cols] tensor or view) with a random orthogonal matrix times `gain`,
// the way torch.nn.init.orthogonal_ draws it (QR of a Gaussian matrix, signs fixed by diag(R)).
void orthogonal_(torch::Tensor matrix, double gain, at::Generator& generator);

// Applies the reference init to every Linear and Conv2d below `module`.
void reference_init(torch::nn::Module& module, at::Generator& generator);

}  // namespace skipframe
