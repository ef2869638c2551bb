#include "agents/nn/tanh_gaussian.h"

#include <cmath>

namespace skipframe {

torch::Tensor bound_log_std(const torch::Tensor& raw, double log_std_min, double log_std_max) {
  return log_std_min + 0.5 * (log_std_max - log_std_min) * (torch::tanh(raw) + 1.0);
}

SquashedSample squashed_gaussian_sample(const torch::Tensor& mu, const torch::Tensor& log_std,
                                        const torch::Tensor& noise) {
  const double half_log_two_pi = 0.5 * std::log(2.0 * M_PI);
  torch::Tensor pre_squash = mu + noise * log_std.exp();
  SquashedSample s;
  s.mean_action = torch::tanh(mu);
  s.action = torch::tanh(pre_squash);
  torch::Tensor gaussian = (-0.5 * noise.pow(2) - log_std).sum(-1, /*keepdim=*/true) - half_log_two_pi * noise.size(-1);
  s.log_prob = gaussian - torch::log(torch::relu(1.0 - s.action.pow(2)) + 1e-6).sum(-1, /*keepdim=*/true);
  return s;
}

}  // namespace skipframe
