#pragma once
// Linear layers whose matrix products run on oneDNN's sgemm instead of LibTorch's BLAS.
//
// LibTorch 1.13 sends torch::nn::Linear to the system BLAS (OpenBLAS 0.3.21 in Debian 12), which
// reaches 64-98 GFLOP/s at one thread on this machine's shapes (128x1024x1024, 128x39200x50),
// while oneDNN's sgemm, the library LibTorch already loads for its convolutions, reaches 127-200
// GFLOP/s on the same products (docs/benchmarks.md). The 1024-wide Q and actor MLPs are the whole
// cost of a state-based update, and the 39,200-wide encoder head is the largest non-convolution
// cost of a pixel update.
//
// GemmLinear is a torch::nn::Linear (same parameters, names, initialisation and checkpoints) whose
// forward goes through gemm_linear. SKIPFRAME_GEMM=torch keeps LibTorch's path everywhere, to
// measure the difference.
#include <torch/nn/modules/linear.h>
#include <torch/types.h>

#include "agents/nn/gemm_backend.h"

namespace skipframe {

// y = x W^T + b over the last dimension of x, with gradients for x, W and b (first order only).
// Float32, CPU, with oneDNN's sgemm; anything else (other dtypes, devices, SKIPFRAME_GEMM=torch)
// goes to torch::nn::functional::linear.
torch::Tensor gemm_linear(const torch::Tensor& input, const torch::Tensor& weight, const torch::Tensor& bias);

class GemmLinearImpl : public torch::nn::LinearImpl {
 public:
  using torch::nn::LinearImpl::LinearImpl;
  torch::Tensor forward(const torch::Tensor& input) { return gemm_linear(input, weight, bias); }
};
TORCH_MODULE(GemmLinear);

}  // namespace skipframe
