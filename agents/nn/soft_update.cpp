#include "agents/nn/soft_update.h"

#include <stdexcept>

namespace skipframe {

namespace {

void check_same_structure(const std::vector<torch::Tensor>& a, const std::vector<torch::Tensor>& b) {
  if (a.size() != b.size()) throw std::invalid_argument("soft_update: modules differ in their parameters");
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!a[i].sizes().equals(b[i].sizes())) throw std::invalid_argument("soft_update: parameter shapes differ");
  }
}

}  // namespace

void soft_update(torch::nn::Module& target, const torch::nn::Module& online, double tau) {
  torch::NoGradGuard no_grad;
  std::vector<torch::Tensor> to = target.parameters();
  const std::vector<torch::Tensor> from = online.parameters();
  check_same_structure(to, from);
  for (std::size_t i = 0; i < to.size(); ++i) to[i].mul_(1.0 - tau).add_(from[i], tau);
}

void hard_update(torch::nn::Module& target, const torch::nn::Module& online) {
  torch::NoGradGuard no_grad;
  std::vector<torch::Tensor> to = target.parameters();
  const std::vector<torch::Tensor> from = online.parameters();
  check_same_structure(to, from);
  for (std::size_t i = 0; i < to.size(); ++i) to[i].copy_(from[i]);
  std::vector<torch::Tensor> to_buffers = target.buffers();
  const std::vector<torch::Tensor> from_buffers = online.buffers();
  for (std::size_t i = 0; i < to_buffers.size() && i < from_buffers.size(); ++i) to_buffers[i].copy_(from_buffers[i]);
}

}  // namespace skipframe
