// Save/load: every module, optimizer state, log_alpha, counter and generator round-trips, so that
// training resumed from a checkpoint continues exactly as uninterrupted training.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

#include "agent_test_helpers.h"
#include "agents/nn/conv_trunk.h"
#include "agents/relabelers/idm_relabeler.h"
#include "core/util/errors.h"

namespace skipframe {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("skipframe_" + name + "_" + std::to_string(::getpid()) + ".pt")).string();
}

void train_a_little(SacAgent& agent, int first_index, int steps) {
  for (int i = 0; i < steps; ++i) {
    const TransitionBatch d1 = testing::random_batch(agent.context(), 6, 100 + first_index + i);
    agent.update(d1, first_index + i);
    TransitionBatch d2 = testing::random_batch(agent.context(), 6, 200 + first_index + i, true);
    IdmRelabeler relabeler(true);
    relabeler.bind(agent, "sac");
    relabeler.update_critic_on_skipped(d2);
  }
}

TEST(Checkpoint, RoundTripResumesExactly) {
  const AgentContext context = testing::small_pixel_context("random_crop");
  const SacConfig config = testing::small_config(true);
  SacAgent original(context, config);
  train_a_little(original, 0, 3);
  const std::string path = temp_path("roundtrip");
  original.save(path);

  SacAgent restored(context, config);  // a fresh agent: different weights until load
  EXPECT_GT(testing::max_abs_diff(original.critic(), restored.critic()), 0.0);
  restored.load(path);
  EXPECT_EQ(testing::max_abs_diff(original.critic(), restored.critic()), 0.0);
  EXPECT_EQ(testing::max_abs_diff(original.critic_target(), restored.critic_target()), 0.0);
  EXPECT_EQ(testing::max_abs_diff(original.actor(), restored.actor()), 0.0);
  EXPECT_EQ(testing::max_abs_diff(*original.inverse_dynamics(), *restored.inverse_dynamics()), 0.0);
  EXPECT_EQ(original.alpha(), restored.alpha());
  EXPECT_EQ(original.full_updates(), restored.full_updates());
  EXPECT_EQ(original.critic_updates(), restored.critic_updates());
  EXPECT_EQ(original.idm_updates(), restored.idm_updates());
  for (const auto& conv : dynamic_cast<ConvTrunk&>(*restored.encoder().trunk).convs()) {
    EXPECT_TRUE(conv->weight.is_contiguous(torch::MemoryFormat::ChannelsLast));
  }

  // Same optimizer moments, generators and augmentation draws: identical continuation.
  train_a_little(original, 3, 2);
  train_a_little(restored, 3, 2);
  EXPECT_EQ(testing::max_abs_diff(original.critic(), restored.critic()), 0.0);
  EXPECT_EQ(testing::max_abs_diff(original.actor(), restored.actor()), 0.0);
  EXPECT_EQ(testing::max_abs_diff(*original.inverse_dynamics(), *restored.inverse_dynamics()), 0.0);
  EXPECT_EQ(original.alpha(), restored.alpha());
  std::filesystem::remove(path);
}

TEST(Checkpoint, RefusesAnotherLayoutOrAMissingFile) {
  const std::string path = temp_path("layout");
  SacAgent with_idm(testing::small_pixel_context(), testing::small_config(true));
  with_idm.save(path);
  SacAgent without_idm(testing::small_pixel_context(), testing::small_config(false));
  EXPECT_THROW(without_idm.load(path), UsageError);
  SacAgent other_actions(testing::small_pixel_context("center_crop", 3), testing::small_config(true));
  EXPECT_THROW(other_actions.load(path), UsageError);
  std::filesystem::remove(path);
  EXPECT_THROW(with_idm.load(path), UsageError);
}

}  // namespace
}  // namespace skipframe
