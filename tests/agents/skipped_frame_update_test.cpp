// The D2 (skipped-frame) update: update_critic changes the critic and its encoder and nothing else;
// the IDM relabeler's fused pass gives the same pseudo-actions and the same critic as
// relabel() followed by update_critic().
#include <gtest/gtest.h>

#include "agent_test_helpers.h"
#include "agents/relabelers/idm_relabeler.h"
#include "agents/api/inverse_dynamics_agent.h"

namespace skipframe {
namespace {

void expect_only_critic_changes(const AgentContext& context, bool with_idm) {
  SacAgent agent(context, testing::small_config(with_idm));
  const TransitionBatch d1 = testing::random_batch(context, 8, 1);
  agent.update(d1, 0);  // leave the initial state: Adam moments, targets and alpha all moved once
  const TransitionBatch d2 = testing::random_batch(context, 8, 2, /*skipped=*/true);
  const auto critic = testing::snapshot(agent.critic());
  const auto actor = testing::snapshot(agent.actor());
  const auto target = testing::snapshot(agent.critic_target());
  const torch::Tensor log_alpha = agent.log_alpha().detach().clone();
  std::map<std::string, torch::Tensor> idm;
  if (with_idm) idm = testing::snapshot(*agent.inverse_dynamics());

  const Metrics m = agent.update_critic(d2);
  EXPECT_TRUE(m.count("critic_loss"));

  const auto moved = testing::changed(critic, agent.critic());
  EXPECT_EQ(moved.size(), critic.size()) << "every critic parameter, encoder included, should move";
  EXPECT_TRUE(testing::changed(actor, agent.actor()).empty());
  EXPECT_TRUE(testing::changed(target, agent.critic_target()).empty());
  EXPECT_TRUE(torch::equal(log_alpha, agent.log_alpha().detach()));
  if (with_idm) {
    EXPECT_TRUE(testing::changed(idm, *agent.inverse_dynamics()).empty());
  }
  EXPECT_EQ(agent.critic_updates(), 2);
  EXPECT_EQ(agent.full_updates(), 1);
}

TEST(SkippedFrameUpdate, ChangesTheCriticAndItsEncoderAndNothingElse) {
  expect_only_critic_changes(testing::small_pixel_context("center_crop"), false);
  expect_only_critic_changes(testing::small_pixel_context("random_crop"), true);
  expect_only_critic_changes(testing::state_context(5, 1), true);
}

void expect_fused_equals_unfused(const AgentContext& context) {
  const SacConfig config = testing::small_config(true);
  SacAgent fused(context, config), unfused(context, config);
  const TransitionBatch d1 = testing::random_batch(context, 8, 4);
  fused.update(d1, 0);
  unfused.update(d1, 0);
  ASSERT_EQ(testing::max_abs_diff(fused.critic(), unfused.critic()), 0.0);

  TransitionBatch a = testing::random_batch(context, 8, 5, /*skipped=*/true);
  TransitionBatch b = a;
  a.actions.assign(a.actions.size(), 9.0f);  // must be overwritten
  IdmRelabeler relabeler(true);
  relabeler.bind(fused, "sac");
  relabeler.update_critic_on_skipped(a);  // the fused path
  inverse_dynamics_of(unfused, "idm", "sac").infer_pseudo_actions(b);
  unfused.update_critic(b);
  ASSERT_EQ(a.actions.size(), b.actions.size());
  for (std::size_t i = 0; i < a.actions.size(); ++i) {
    EXPECT_NEAR(a.actions[i], b.actions[i], 1e-6);
    EXPECT_LE(std::abs(a.actions[i]), 1.0f);
  }
  EXPECT_LT(testing::max_abs_diff(fused.critic(), unfused.critic()), 1e-6);
  EXPECT_EQ(testing::max_abs_diff(fused.actor(), unfused.actor()), 0.0);
}

// On an update that collects no metrics the fused pass does not copy the labels back, and trains
// the critic exactly as on one that does.
void expect_fused_equals_unfused_without_metrics(const AgentContext& context) {
  SacConfig config = testing::small_config(true);
  config.metrics_interval = 2;  // update() is critic update 0; the D2 update below is 1: no metrics
  SacAgent fused(context, config), unfused(context, config);
  const TransitionBatch d1 = testing::random_batch(context, 8, 4);
  fused.update(d1, 0);
  unfused.update(d1, 0);
  TransitionBatch a = testing::random_batch(context, 8, 5, /*skipped=*/true);
  TransitionBatch b = a;
  IdmRelabeler relabeler(true);
  relabeler.bind(fused, "sac");
  EXPECT_TRUE(relabeler.update_critic_on_skipped(a).empty());
  inverse_dynamics_of(unfused, "idm", "sac").infer_pseudo_actions(b);
  unfused.update_critic(b);
  EXPECT_LT(testing::max_abs_diff(fused.critic(), unfused.critic()), 1e-6);
}

TEST(SkippedFrameUpdate, FusedIdmPassEqualsRelabelThenUpdateCriticOnUpdatesWithoutMetrics) {
  expect_fused_equals_unfused_without_metrics(testing::small_pixel_context("center_crop"));
  expect_fused_equals_unfused_without_metrics(testing::state_context(5, 2));
}

TEST(SkippedFrameUpdate, FusedIdmPassEqualsRelabelThenUpdateCritic) {
  expect_fused_equals_unfused(testing::small_pixel_context("center_crop"));
  expect_fused_equals_unfused(testing::small_pixel_context("random_crop"));
  expect_fused_equals_unfused(testing::state_context(5, 2));
}

TEST(SkippedFrameUpdate, PseudoActionsCarryNoGradientAndComeFromCenterCrops) {
  // Under random_crop training the labels still come from the center crop: they equal the labels
  // of an identical agent whose training augmentation is the center crop.
  const SacConfig config = testing::small_config(true);
  SacAgent rad(testing::small_pixel_context("random_crop"), config);
  SacAgent sac(testing::small_pixel_context("center_crop"), config);
  TransitionBatch x = testing::random_batch(rad.context(), 6, 8, true), y = x;
  inverse_dynamics_of(rad, "idm", "sac").infer_pseudo_actions(x);
  inverse_dynamics_of(sac, "idm", "sac").infer_pseudo_actions(y);
  for (std::size_t i = 0; i < x.actions.size(); ++i) EXPECT_FLOAT_EQ(x.actions[i], y.actions[i]);
}

}  // namespace
}  // namespace skipframe
