// The SAC objectives: the critic target on a hand-computed batch, the agent's TD target against
// its own networks, and the temperature update's sign.
#include <gtest/gtest.h>

#include "agent_test_helpers.h"
#include "agents/sac/sac_losses.h"
#include "agents/nn/tanh_gaussian.h"

namespace skipframe {
namespace {

TEST(SoftTdTarget, HandComputedBatch) {
  // y = r + not_done * gamma * (min(Q1', Q2') - alpha * log pi'), not_done = 1.
  const torch::Tensor reward = torch::tensor({{1.0f}, {0.5f}, {-2.0f}});
  const torch::Tensor not_done = torch::ones({3, 1});
  const torch::Tensor q1 = torch::tensor({{2.0f}, {3.0f}, {0.0f}});
  const torch::Tensor q2 = torch::tensor({{2.5f}, {1.0f}, {-1.0f}});
  const torch::Tensor log_pi = torch::tensor({{-1.0f}, {0.5f}, {2.0f}});
  const torch::Tensor alpha = torch::tensor(0.1, torch::kDouble);
  const torch::Tensor y = soft_td_target(reward, not_done, q1, q2, log_pi, alpha, 0.99);
  EXPECT_NEAR(y[0][0].item<double>(), 1.0 + 0.99 * (2.0 + 0.1), 1e-6);   // 3.079
  EXPECT_NEAR(y[1][0].item<double>(), 0.5 + 0.99 * (1.0 - 0.05), 1e-6);  // 1.4405
  EXPECT_NEAR(y[2][0].item<double>(), -2.0 + 0.99 * (-1.0 - 0.2), 1e-6); // -3.188
  EXPECT_FALSE(y.requires_grad());
}

TEST(CriticLoss, SumOfTwoMeanSquaredErrors) {
  const torch::Tensor y = torch::tensor({{1.0f}, {2.0f}});
  const torch::Tensor loss = critic_loss(torch::tensor({{0.0f}, {2.0f}}), torch::tensor({{1.0f}, {4.0f}}), y);
  EXPECT_NEAR(loss.item<double>(), (1.0 + 0.0) / 2 + (0.0 + 4.0) / 2, 1e-6);
}

TEST(SacAgentTdTarget, MatchesTheFormulaOnTheAgentsOwnNetworks) {
  const AgentContext context = testing::small_pixel_context();
  SacAgent agent(context, testing::small_config());
  const TransitionBatch batch = testing::random_batch(context, 5, 11);
  const torch::Tensor next_obs = agent.evaluation_input(batch, /*next=*/true);
  const torch::Tensor reward = torch::tensor(batch.rewards).reshape({5, 1});
  const torch::Tensor not_done = torch::ones({5, 1});
  const torch::Tensor eps = torch::randn({5, 2});
  const torch::Tensor y = agent.td_target(next_obs, reward, not_done, eps);

  torch::NoGradGuard no_grad;
  const auto [mu, log_std] = agent.actor().forward(agent.critic().encoder->trunk->forward(next_obs));
  const SquashedSample s = squashed_gaussian_sample(mu, log_std, eps);
  const torch::Tensor zt = agent.critic_target().encoder->forward(next_obs);
  const auto [q1, q2] = agent.critic_target().q(zt, s.action);
  const double alpha = agent.alpha();
  EXPECT_NEAR(alpha, 0.1, 1e-12);  // init_temperature
  const torch::Tensor expected = reward + 0.99 * (torch::min(q1, q2) - alpha * s.log_prob);
  EXPECT_TRUE(torch::allclose(y, expected, 1e-5, 1e-5));
}

TEST(TemperatureLoss, EntropyBelowTargetRaisesAlpha) {
  // log pi = 3: entropy estimate -3, below a target of -1: the gradient on log_alpha is negative.
  torch::Tensor log_alpha = torch::tensor(std::log(0.1), torch::kDouble).requires_grad_(true);
  const torch::Tensor log_pi = torch::full({4, 1}, 3.0f);
  temperature_loss(log_alpha, log_pi, -1.0).backward();
  EXPECT_LT(log_alpha.grad().item<double>(), 0.0);
  EXPECT_NEAR(log_alpha.grad().item<double>(), 0.1 * (-3.0 + 1.0), 1e-9);  // alpha * (-log pi - target)
  torch::Tensor other = torch::tensor(std::log(0.1), torch::kDouble).requires_grad_(true);
  temperature_loss(other, torch::full({4, 1}, -3.0f), -1.0).backward();  // entropy 3 above -1
  EXPECT_GT(other.grad().item<double>(), 0.0);
}

TEST(SacAgentTemperature, AlphaRisesWhenEntropyIsBelowTargetAndFallsWhenAbove) {
  const AgentContext context = testing::small_pixel_context();
  const TransitionBatch batch = testing::random_batch(context, 8, 5);
  SacConfig high = testing::small_config();
  high.target_entropy = 10.0;  // above any entropy a tanh-squashed policy on [-1, 1]^2 reaches
  SacAgent below(context, high);
  below.update(batch, 0);  // index 0: the actor and temperature step runs
  EXPECT_GT(below.alpha(), 0.1);
  SacConfig low = testing::small_config();
  low.target_entropy = -100.0;
  SacAgent above(context, low);
  above.update(batch, 0);
  EXPECT_LT(above.alpha(), 0.1);
  EXPECT_DOUBLE_EQ(SacAgent(context, testing::small_config()).target_entropy(), -2.0);  // -|A|
}

}  // namespace
}  // namespace skipframe
