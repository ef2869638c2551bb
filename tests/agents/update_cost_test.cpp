// The analytic cost model of `bench update` against an independent count by hand.
#include <gtest/gtest.h>

#include "agents/sac/update_cost.h"

namespace skipframe {
namespace {

// FLOPs (multiply-add = 2) of one pixel critic update at batch b: convolutions forward (online s'
// for a', target s', online s) and backward (weight gradients everywhere, input gradients but for
// the first layer), the encoder FC, the actor MLP on s', the Q MLPs (target forward, online
// forward and backward).
double hand_counted_critic_flops(int b, int a, int hidden) {
  double trunk = 0.0, trunk_input_grad = 0.0;
  int size = (84 - 3) / 2 + 1;
  const double first = 2.0 * 9 * 32 * 9 * size * size;
  trunk += first;
  for (int l = 1; l < 4; ++l) {
    size -= 2;
    const double conv = 2.0 * 32 * 32 * 9 * size * size;
    trunk += conv;
    trunk_input_grad += conv;
  }
  const double fc = 2.0 * 32 * 35 * 35 * 50;
  const double q = 2.0 * ((50 + a) * hidden + hidden * hidden + hidden);
  const double actor = 2.0 * (50 * hidden + hidden * hidden + hidden * 2 * a);
  const double per_sample = 3 * trunk + trunk + trunk_input_grad  // 3 forwards + backward
                            + 3 * fc + 2 * fc                      // 3 heads + critic head backward
                            + actor + 2 * q + 2 * q + 2 * 2 * q;   // actor, target Qs, online Qs fwd + bwd
  return per_sample * b;
}

TEST(UpdateCost, PixelCriticFlopsMatchTheHandCount) {
  AgentContext context;  // 9 x 100 x 100 frames, cropped to 84
  context.action_dim = 6;
  const SacConfig config;  // hidden 1024, 4 x 32 filters, feature 50
  const double flops = critic_update_flops(context, config, 128);
  EXPECT_NEAR(flops, hand_counted_critic_flops(128, 6, 1024), 1e-9 * flops);
  EXPECT_NEAR(flops / 1e9, 58.06, 0.01);  // docs/agents.md's 58.1 GFLOP
  // Linear in the batch.
  EXPECT_NEAR(critic_update_flops(context, config, 256), 2 * flops, 1e-9 * flops);
}

TEST(UpdateCost, LargeConvolutionIsTheSecondLayer) {
  SacConfig config;
  // 32 -> 32 filters, 3 x 3, from 41 x 41 (84 after the stride-2 first layer) to 39 x 39.
  EXPECT_DOUBLE_EQ(large_conv_forward_flops(config, 128), 2.0 * 128 * 32 * 32 * 9 * 39 * 39);
}

TEST(UpdateCost, StateCriticFlopsCountTheMlps) {
  AgentContext context;
  context.kind = ObservationKind::States;
  context.channels = 5;  // cartpole
  context.action_dim = 1;
  SacConfig config;
  config.hidden_dim = 8;
  config.feature_dim = 4;
  config.state_trunk_layers = 1;
  config.state_trunk_dim = 6;
  // trunk 5->6 (fwd 60 each), head 6->4 (48), actor head 48 + MLP 4*8*2 + 8*8*2 + 8*2*2 = 224,
  // Q: (4+1)*8*2 + 8*8*2 + 8*2 = 224 each.
  const double trunk = 60, head = 48, actor = 48 + 64 + 128 + 32, q = 80 + 128 + 16;
  const double forwards = 3 * trunk + 2 * head + actor + 2 * q + 2 * q;
  const double backward = 2 * 2 * q + 2 * head + trunk + 0;  // no input gradient into the observation
  EXPECT_DOUBLE_EQ(critic_update_flops(context, config, 1), forwards + backward);
}

}  // namespace
}  // namespace skipframe
