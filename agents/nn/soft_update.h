#pragma once
// EMA of a target network: target <- tau * online + (1 - tau) * target, parameter by parameter
// (the reference's utils.soft_update_params). Both modules must have the same structure.
#include <torch/nn/module.h>

namespace skipframe {

void soft_update(torch::nn::Module& target, const torch::nn::Module& online, double tau);

// target <- online exactly (parameters and buffers): the target's initial copy.
void hard_update(torch::nn::Module& target, const torch::nn::Module& online);

}  // namespace skipframe
