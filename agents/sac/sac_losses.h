#pragma once
// The SAC objectives as pure tensor functions (the reference's update_critic and
// update_actor_and_alpha), so that tests can check them on hand-computed numbers.
#include <torch/types.h>

namespace skipframe {

// y = r + not_done * discount * (min(Q1', Q2') - alpha * log pi(a'|s')), all [B, 1]; no gradient.
torch::Tensor soft_td_target(const torch::Tensor& reward, const torch::Tensor& not_done, const torch::Tensor& next_q1,
                             const torch::Tensor& next_q2, const torch::Tensor& next_log_prob,
                             const torch::Tensor& alpha, double discount);

// MSE(Q1, y) + MSE(Q2, y).
torch::Tensor critic_loss(const torch::Tensor& q1, const torch::Tensor& q2, const torch::Tensor& target);

// mean(alpha * log pi - min(Q1, Q2)), alpha detached.
torch::Tensor actor_loss(const torch::Tensor& alpha, const torch::Tensor& log_prob, const torch::Tensor& q1,
                         const torch::Tensor& q2);

// mean(alpha * (-log pi - target_entropy)) with alpha = exp(log_alpha) and the bracket detached:
// when the policy's entropy estimate -log pi is below the target, the gradient on log_alpha is
// negative and a descent step raises alpha.
torch::Tensor temperature_loss(const torch::Tensor& log_alpha, const torch::Tensor& log_prob, double target_entropy);

}  // namespace skipframe
