#pragma once
// The tanh-squashed Gaussian policy of SAC (Haarnoja et al. 2018, appendix C), computed as the
// reference does: u = mu + eps * exp(log_std), a = tanh(u),
//   log pi(a) = sum_i (-eps_i^2 / 2 - log_std_i) - |A|/2 log(2 pi) - sum_i log(relu(1 - a_i^2) + 1e-6).
// The 1e-6 and the relu keep the correction finite where tanh saturates.
#include <torch/types.h>

namespace skipframe {

struct SquashedSample {
  torch::Tensor mean_action;  // tanh(mu): the deterministic (evaluation) action
  torch::Tensor action;       // tanh(mu + eps * std)
  torch::Tensor log_prob;     // [B, 1]
};

// log_std from the raw network output, squashed into [min, max] by tanh (the reference's bound).
torch::Tensor bound_log_std(const torch::Tensor& raw, double log_std_min, double log_std_max);

// `noise` is the standard normal eps, [B, |A|].
SquashedSample squashed_gaussian_sample(const torch::Tensor& mu, const torch::Tensor& log_std,
                                        const torch::Tensor& noise);

}  // namespace skipframe
