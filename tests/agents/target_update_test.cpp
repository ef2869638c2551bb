// Target networks: the EMA arithmetic, and the schedule of the full update (actor, temperature
// and targets every 2 updates, critic every update).
#include <gtest/gtest.h>

#include "agent_test_helpers.h"
#include "agents/nn/soft_update.h"

namespace skipframe {
namespace {

TEST(SoftUpdate, TargetMovesTauTowardsOnline) {
  torch::nn::Linear online(3, 2), target(3, 2);
  {
    torch::NoGradGuard no_grad;
    online->weight.fill_(1.0);
    online->bias.fill_(-2.0);
    target->weight.fill_(0.0);
    target->bias.fill_(4.0);
  }
  soft_update(*target, *online, 0.05);
  EXPECT_TRUE(torch::allclose(target->weight, torch::full({2, 3}, 0.05)));
  EXPECT_TRUE(torch::allclose(target->bias, torch::full({2}, 0.05 * -2.0 + 0.95 * 4.0)));
  soft_update(*target, *online, 0.05);
  EXPECT_TRUE(torch::allclose(target->weight, torch::full({2, 3}, 0.05 + 0.95 * 0.05)));
  hard_update(*target, *online);
  EXPECT_TRUE(torch::equal(target->weight, online->weight));
}

TEST(SacAgentTargets, CriticTauForQEncoderTauForEncoderOnTheirSchedule) {
  const AgentContext context = testing::small_pixel_context();
  SacAgent agent(context, testing::small_config());
  const TransitionBatch batch = testing::random_batch(context, 6, 21);
  // The target starts as an exact copy of the critic.
  EXPECT_EQ(testing::max_abs_diff(agent.critic(), agent.critic_target()), 0.0);

  agent.update(batch, 1);  // odd index: critic only, no actor, no targets
  const auto target_before = testing::snapshot(agent.critic_target());
  const auto actor_before = testing::snapshot(agent.actor());
  const double alpha_before = agent.alpha();
  agent.update(batch, 3);
  EXPECT_TRUE(testing::changed(target_before, agent.critic_target()).empty());
  EXPECT_TRUE(testing::changed(actor_before, agent.actor()).empty());
  EXPECT_EQ(agent.alpha(), alpha_before);

  agent.update(batch, 4);  // even index: actor, temperature and targets
  EXPECT_FALSE(testing::changed(actor_before, agent.actor()).empty());
  EXPECT_NE(agent.alpha(), alpha_before);
  const auto online = testing::snapshot(agent.critic());
  for (const auto& item : agent.critic_target().named_parameters()) {
    const double tau = item.key().rfind("encoder.", 0) == 0 ? 0.05 : 0.01;
    const torch::Tensor expected = tau * online.at(item.key()) + (1.0 - tau) * target_before.at(item.key());
    EXPECT_TRUE(torch::allclose(item.value(), expected, 1e-6, 1e-7)) << item.key();
  }
  EXPECT_EQ(agent.full_updates(), 3);
  EXPECT_EQ(agent.critic_updates(), 3);
}

TEST(SacAgentUpdate, ActorStepLeavesTheSharedTrunkToTheCritic) {
  // The actor loss must not move the critic's encoder (the reference detaches it for the actor).
  const AgentContext context = testing::small_pixel_context();
  SacConfig config = testing::small_config();
  config.critic_lr = 1e-30;  // the critic step then leaves the critic numerically unchanged
  SacAgent agent(context, config);
  const TransitionBatch batch = testing::random_batch(context, 6, 2);
  const auto critic_before = testing::snapshot(agent.critic());
  const auto actor_before = testing::snapshot(agent.actor());
  agent.update(batch, 1);
  const Metrics m = agent.update(batch, 0);
  EXPECT_TRUE(m.count("actor_loss") && m.count("critic_loss") && m.count("alpha") && m.count("batch_reward"));
  for (const auto& item : agent.critic().named_parameters()) {
    if (item.key().rfind("encoder.trunk", 0) != 0) continue;
    EXPECT_TRUE(torch::allclose(item.value(), critic_before.at(item.key()), 0.0, 1e-20)) << item.key();
  }
  // ...while the actor's own head (after the detach point) is trained by it.
  const auto moved = testing::changed(actor_before, agent.actor());
  EXPECT_NE(std::find(moved.begin(), moved.end(), "head.fc.weight"), moved.end());
}

TEST(SacAgentUpdate, MetricsOnlyOnTheMetricsInterval) {
  const AgentContext context = testing::small_pixel_context();
  SacConfig config = testing::small_config();
  config.metrics_interval = 10;
  SacAgent agent(context, config);
  const TransitionBatch batch = testing::random_batch(context, 4, 2);
  EXPECT_TRUE(agent.update(batch, 3).empty());
  EXPECT_FALSE(agent.update(batch, 10).empty());
}

}  // namespace
}  // namespace skipframe
