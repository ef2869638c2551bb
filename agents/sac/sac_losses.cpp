#include "agents/sac/sac_losses.h"

namespace skipframe {

torch::Tensor soft_td_target(const torch::Tensor& reward, const torch::Tensor& not_done, const torch::Tensor& next_q1,
                             const torch::Tensor& next_q2, const torch::Tensor& next_log_prob,
                             const torch::Tensor& alpha, double discount) {
  torch::NoGradGuard no_grad;
  const torch::Tensor next_v = torch::min(next_q1, next_q2) - alpha.detach() * next_log_prob;
  return reward + not_done * discount * next_v;
}

torch::Tensor critic_loss(const torch::Tensor& q1, const torch::Tensor& q2, const torch::Tensor& target) {
  return torch::mse_loss(q1, target) + torch::mse_loss(q2, target);
}

torch::Tensor actor_loss(const torch::Tensor& alpha, const torch::Tensor& log_prob, const torch::Tensor& q1,
                         const torch::Tensor& q2) {
  return (alpha.detach() * log_prob - torch::min(q1, q2)).mean();
}

torch::Tensor temperature_loss(const torch::Tensor& log_alpha, const torch::Tensor& log_prob, double target_entropy) {
  return (log_alpha.exp() * (-log_prob - target_entropy).detach()).mean();
}

}  // namespace skipframe
