#include "agents/nn/weight_init.h"

#include <torch/nn/modules/conv.h>
#include <torch/nn/modules/linear.h>

#include <cmath>

namespace skipframe {

void orthogonal_(torch::Tensor matrix, double gain, at::Generator& generator) {
  torch::NoGradGuard no_grad;
  const std::int64_t rows = matrix.size(0);
  const std::int64_t cols = matrix.numel() / rows;
  torch::Tensor gaussian = at::randn({rows, cols}, generator, torch::kFloat);
  if (rows < cols) gaussian = gaussian.t();
  auto [q, r] = at::linalg_qr(gaussian);  // reduced: q has orthonormal columns
  q = q * at::sign(at::diagonal(r));      // makes the distribution uniform (Haar)
  if (rows < cols) q = q.t();
  matrix.copy_(q.reshape(matrix.sizes()).mul_(gain));
}

void reference_init(torch::nn::Module& module, at::Generator& generator) {
  torch::NoGradGuard no_grad;
  if (auto* linear = dynamic_cast<torch::nn::LinearImpl*>(&module)) {
    orthogonal_(linear->weight, 1.0, generator);
    if (linear->bias.defined()) linear->bias.zero_();
  } else if (auto* conv = dynamic_cast<torch::nn::Conv2dImpl*>(&module)) {
    torch::Tensor& w = conv->weight;
    TORCH_CHECK(w.size(2) == w.size(3), "delta-orthogonal init needs square kernels");
    w.zero_();
    if (conv->bias.defined()) conv->bias.zero_();
    const std::int64_t mid = w.size(2) / 2;
    orthogonal_(w.select(3, mid).select(2, mid), std::sqrt(2.0), generator);  // calculate_gain('relu')
  }
  // Children in registration order (modules(include_self) would need a shared_ptr-owned root).
  for (const auto& child : module.children()) reference_init(*child, generator);
}

}  // namespace skipframe
