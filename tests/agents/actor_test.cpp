// The actor: shapes, log-std bounds, action bounds, and the tanh-Gaussian log-probability against
// the closed form computed by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "agent_test_helpers.h"
#include "agents/nn/actor.h"
#include "agents/nn/tanh_gaussian.h"

namespace skipframe {
namespace {

TEST(TanhGaussian, LogProbMatchesHandComputedClosedForm) {
  // Two samples, |A| = 2.
  const double mu[2][2] = {{0.5, -1.0}, {0.0, 2.0}};
  const double log_std[2][2] = {{-0.5, 0.2}, {-2.0, 1.0}};
  const double eps[2][2] = {{0.3, -1.2}, {1.5, 0.1}};
  const auto as_tensor = [](const double (&v)[2][2]) {
    return torch::tensor({{v[0][0], v[0][1]}, {v[1][0], v[1][1]}}, torch::kFloat);
  };
  const SquashedSample s = squashed_gaussian_sample(as_tensor(mu), as_tensor(log_std), as_tensor(eps));
  ASSERT_EQ(s.action.sizes(), (std::vector<std::int64_t>{2, 2}));
  ASSERT_EQ(s.log_prob.sizes(), (std::vector<std::int64_t>{2, 1}));
  for (int b = 0; b < 2; ++b) {
    double expected = 0.0;
    double change_of_variables = 0.0;  // the exact density of tanh(u), without the 1e-6
    for (int i = 0; i < 2; ++i) {
      const double std_dev = std::exp(log_std[b][i]);
      const double u = mu[b][i] + eps[b][i] * std_dev;
      const double a = std::tanh(u);
      EXPECT_NEAR(s.action[b][i].item<double>(), a, 1e-6);
      EXPECT_NEAR(s.mean_action[b][i].item<double>(), std::tanh(mu[b][i]), 1e-6);
      const double gaussian = -0.5 * eps[b][i] * eps[b][i] - log_std[b][i] - 0.5 * std::log(2.0 * M_PI);
      expected += gaussian - std::log(1.0 - a * a + 1e-6);
      const double normal_density = -0.5 * std::pow((u - mu[b][i]) / std_dev, 2) - std::log(std_dev) - 0.5 * std::log(2.0 * M_PI);
      change_of_variables += normal_density - std::log(1.0 - a * a);
    }
    EXPECT_NEAR(s.log_prob[b][0].item<double>(), expected, 1e-4);
    EXPECT_NEAR(s.log_prob[b][0].item<double>(), change_of_variables, 1e-3);  // the 1e-6 is negligible here
  }
}

TEST(TanhGaussian, LogStdIsBoundedIntoTheRange) {
  const torch::Tensor raw = torch::tensor({-1e4, -3.0, 0.0, 3.0, 1e4});
  const torch::Tensor log_std = bound_log_std(raw, -10.0, 2.0);
  EXPECT_NEAR(log_std[0].item<double>(), -10.0, 1e-6);
  EXPECT_NEAR(log_std[2].item<double>(), -4.0, 1e-6);  // midpoint
  EXPECT_NEAR(log_std[4].item<double>(), 2.0, 1e-6);
  EXPECT_TRUE((log_std >= -10.0).all().item<bool>());
  EXPECT_TRUE((log_std <= 2.0).all().item<bool>());
}

TEST(Actor, ShapesAndBoundsOnExtremeInputs) {
  torch::manual_seed(0);
  Actor actor(/*trunk_dim=*/20, /*feature_dim=*/8, /*encoder_tanh=*/false, /*hidden_dim=*/16, /*action_dim=*/3, -10.0, 2.0);
  const torch::Tensor features = torch::randn({64, 20}) * 1000.0;  // drives the log-std raw output to saturation
  const auto [mu, log_std] = actor.forward(features);
  EXPECT_EQ(mu.sizes(), (std::vector<std::int64_t>{64, 3}));
  EXPECT_EQ(log_std.sizes(), (std::vector<std::int64_t>{64, 3}));
  EXPECT_TRUE((log_std >= -10.0).all().item<bool>());
  EXPECT_TRUE((log_std <= 2.0).all().item<bool>());
  const SquashedSample s = squashed_gaussian_sample(mu, log_std, torch::randn({64, 3}));
  EXPECT_TRUE((s.action.abs() <= 1.0).all().item<bool>());
  EXPECT_TRUE(torch::isfinite(s.log_prob).all().item<bool>());
}

TEST(SacAgentAct, ActionsInBoundsMeanDeterministicSampleNot) {
  const AgentContext context = testing::small_pixel_context("center_crop", 3);
  SacAgent agent(context, testing::small_config());
  const TransitionBatch batch = testing::random_batch(context, 1, 3);
  Observation obs;
  obs.kind = ObservationKind::Pixels;
  obs.pixels = batch.obs_pixels;
  const std::vector<double> mean1 = agent.act(obs, ActMode::Mean);
  const std::vector<double> mean2 = agent.act(obs, ActMode::Mean);
  const std::vector<double> sample1 = agent.act(obs, ActMode::Sample);
  const std::vector<double> sample2 = agent.act(obs, ActMode::Sample);
  ASSERT_EQ(mean1.size(), 3u);
  EXPECT_EQ(mean1, mean2);
  EXPECT_NE(sample1, sample2);
  for (double v : sample1) EXPECT_LE(std::abs(v), 1.0);
}

}  // namespace
}  // namespace skipframe
