// Timings of the hot paths at the real sizes (batch 128, 100x100 frames cropped to 84, hidden 1024).
// DISABLED_ by default: they print numbers and check nothing about time. Run with
//   test_agents --gtest_also_run_disabled_tests --gtest_filter='*Timing*'
// (SKIPFRAME_TIMING_THREADS=2 for two threads). The lead's `bench update` is the maintained
// benchmark; these are the numbers the agent layer was designed against (docs/agents.md).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>

#include "agent_test_helpers.h"
#include "agents/relabelers/idm_relabeler.h"
#include "agents/nn/conv_trunk.h"
#include "agents/api/method.h"
#include "agents/sac/sac_agent.h"
#include "agents/sac/update_cost.h"
#include "augment/augmentation.h"

namespace skipframe {
namespace {

using Clock = std::chrono::steady_clock;

template <typename F>
double best_seconds(int repeats, F&& f) {
  f();  // warm-up: allocations, oneDNN primitive caches
  double best = 1e30;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = Clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count());
  }
  return best;
}

int timing_threads() {
  const char* env = std::getenv("SKIPFRAME_TIMING_THREADS");
  return env ? std::atoi(env) : 1;
}

AgentContext real_context(const std::string& augmentation) {
  AgentContext c;
  c.kind = ObservationKind::Pixels;
  c.channels = 9;
  c.height = 100;
  c.width = 100;
  c.action_dim = 6;  // cheetah
  c.augmentation = augmentation;
  return c;
}

TEST(DISABLED_Timing, MatmulAndLargeConvForward) {
  torch::set_num_threads(timing_threads());
  torch::NoGradGuard no_grad;
  const torch::Tensor a = torch::randn({1024, 1024}), b = torch::randn({1024, 1024});
  const double mm = best_seconds(10, [&] { torch::mm(a, b); });
  std::printf("threads %d: matmul 1024^3 %.1f GFLOP/s\n", timing_threads(), 2.0 * 1024 * 1024 * 1024 / mm / 1e9);
  const torch::Tensor x = torch::rand({128, 32, 39, 39}).contiguous(torch::MemoryFormat::ChannelsLast);
  const torch::Tensor w = torch::randn({32, 32, 3, 3}).contiguous(torch::MemoryFormat::ChannelsLast);
  const double conv = best_seconds(5, [&] { torch::conv2d(x, w); });
  std::printf("threads %d: conv 32->32 3x3, 128x39x39, NHWC: %.1f ms, %.1f GFLOP/s\n", timing_threads(), conv * 1e3,
              2.0 * 128 * 37 * 37 * 32 * 32 * 9 / conv / 1e9);
}

TEST(DISABLED_Timing, PixelCriticUpdateAndAgentSteps) {
  torch::set_num_threads(timing_threads());
  const int b = 128;
  {
    torch::NoGradGuard no_grad;
    const torch::Tensor x = torch::rand({b, 32, 39, 39}).contiguous(torch::MemoryFormat::ChannelsLast);
    const torch::Tensor w = torch::randn({32, 32, 3, 3}).contiguous(torch::MemoryFormat::ChannelsLast);
    const double conv = best_seconds(5, [&] { torch::conv2d(x, w); });
    std::printf("conv reference: %.1f GFLOP/s\n", 2.0 * b * 37 * 37 * 32 * 32 * 9 / conv / 1e9);
  }
  const AgentContext context = real_context("center_crop");
  const TransitionBatch d1 = testing::random_batch(context, b, 1);
  TransitionBatch d2 = testing::random_batch(context, b, 2, true);

  Method sac = make_method("sac", context);
  const double critic = best_seconds(3, [&] { sac.agent->update_critic(d1); });
  const double flops = critic_update_flops(context, SacConfig{}, b);
  std::printf("threads %d: pixel critic update, batch %d: %.0f ms, %.1f GFLOP -> %.1f GFLOP/s\n", timing_threads(), b,
              critic * 1e3, flops / 1e9, flops / critic / 1e9);

  std::int64_t index = 0;
  const double sac_step = best_seconds(3, [&] {
    sac.agent->update(d1, index);
    sac.agent->update(d1, index + 1);  // both phases of the actor/target schedule
    sac.agent->update_critic(d1);
    sac.agent->update_critic(d1);
    index += 2;
  }) / 2;
  std::printf("sac agent step (update + 1 extra D1 critic update): %.0f ms\n", sac_step * 1e3);
  for (const std::string mode : {"sequential", "shared_forward", "joint"}) {
    Method idm = make_method("sac_idm", context, {{"idm_update", mode}});
    const double idm_step = best_seconds(3, [&] {
      idm.agent->update(d1, index);
      idm.agent->update(d1, index + 1);
      idm.relabeler->update_critic_on_skipped(d2);
      idm.relabeler->update_critic_on_skipped(d2);
      index += 2;
    }) / 2;
    std::printf("sac_idm agent step, idm_update=%s: %.0f ms = %.2fx sac\n", mode.c_str(), idm_step * 1e3,
                idm_step / sac_step);
  }
}

}  // namespace
}  // namespace skipframe

namespace skipframe {
namespace {

// Where a pixel critic update's time goes (batch 128), piece by piece.
TEST(DISABLED_Timing, CriticUpdateBreakdown) {
  torch::set_num_threads(timing_threads());
  const int b = 128;
  const AgentContext context = real_context("center_crop");
  const TransitionBatch d1 = testing::random_batch(context, b, 1);
  SacAgent agent(context, SacConfig{});
  Augmentation& aug = *agent.augmentation();
  // Each call's result is dropped before the next, as in the update loop (holding it would make
  // every call page-fault a fresh 65 MB block).
  const double gather = best_seconds(5, [&] {
    aug.augment_pair(d1.obs_pixels.data(), d1.next_obs_pixels.data(), b, 9, 100, 100, torch::kCPU);
  });
  const torch::Tensor pair = aug.augment_pair(d1.obs_pixels.data(), d1.next_obs_pixels.data(), b, 9, 100, 100, torch::kCPU);
  aug.set_channels_last(false);
  const double gather_nchw = best_seconds(5, [&] {
    aug.augment_pair(d1.obs_pixels.data(), d1.next_obs_pixels.data(), b, 9, 100, 100, torch::kCPU);
  });
  const torch::Tensor plain = aug.augment_pair(d1.obs_pixels.data(), d1.next_obs_pixels.data(), b, 9, 100, 100, torch::kCPU);
  const double to_nhwc = best_seconds(5, [&] { plain.contiguous(torch::MemoryFormat::ChannelsLast); });
  aug.set_channels_last(true);
  std::printf("gather NCHW %.1f ms, NCHW->NHWC copy %.1f ms\n", gather_nchw * 1e3, to_nhwc * 1e3);
  const torch::Tensor obs = pair.narrow(0, 0, b), next = pair.narrow(0, b, b);
  const torch::Tensor action = torch::rand({b, 6}) * 2 - 1;
  Critic& critic = agent.critic();
  double trunk_nograd = 0, head_nograd = 0;
  {
    torch::NoGradGuard no_grad;
    torch::Tensor h;
    trunk_nograd = best_seconds(3, [&] { h = critic.encoder->trunk->forward(next); });
    head_nograd = best_seconds(3, [&] { critic.encoder->head->forward(h); });
  }
  torch::Tensor loss;
  const double forward_grad = best_seconds(3, [&] {
    const torch::Tensor z = critic.encoder->forward(obs);
    const auto [q1, q2] = critic.q(z, action);
    loss = q1.mean() + q2.mean();
  });
  double backward = 1e30;
  for (int i = 0; i < 3; ++i) {
    const torch::Tensor z = critic.encoder->forward(obs);
    const auto [q1, q2] = critic.q(z, action);
    const torch::Tensor l = q1.mean() + q2.mean();
    const auto t0 = Clock::now();
    l.backward();
    backward = std::min(backward, std::chrono::duration<double>(Clock::now() - t0).count());
  }
  {
    // Per conv layer: forward, input gradient, weight (+ bias) gradient.
    torch::NoGradGuard no_grad;
    torch::Tensor x = obs.contiguous(torch::MemoryFormat::ChannelsLast);
    for (torch::nn::Conv2d conv : dynamic_cast<ConvTrunk&>(*critic.encoder->trunk).convs()) {
      const auto stride = conv->options.stride();
      torch::Tensor y;
      const double f = best_seconds(3, [&] { y = conv->forward(x); });
      const torch::Tensor gy = torch::randn_like(y);
      const double bi = best_seconds(3, [&] {
        at::convolution_backward(gy, x, conv->weight, c10::IntArrayRef{conv->weight.size(0)}, *stride, {0, 0}, {1, 1}, false,
                                 {0, 0}, 1, {true, false, false});
      });
      const double bw = best_seconds(3, [&] {
        at::convolution_backward(gy, x, conv->weight, c10::IntArrayRef{conv->weight.size(0)}, *stride, {0, 0}, {1, 1}, false,
                                 {0, 0}, 1, {false, true, true});
      });
      const double flops = 2.0 * y.numel() * conv->weight.size(1) * 9;
      std::printf("conv %ld->%ld at %ldx%ld: fwd %.1f ms (%.0f GF/s), grad input %.1f ms (%.0f), grad weight %.1f ms (%.0f)\n",
                  (long)conv->weight.size(1), (long)conv->weight.size(0), (long)y.size(2), (long)y.size(3), f * 1e3,
                  flops / f / 1e9, bi * 1e3, flops / bi / 1e9, bw * 1e3, flops / bw / 1e9);
      x = y.relu();
    }
  }
  torch::optim::Adam adam(critic.parameters(), torch::optim::AdamOptions(1e-3));
  const double adam_step = best_seconds(3, [&] { adam.step(); });
  std::printf("threads %d, batch %d: gather obs+next %.1f ms | trunk fwd no-grad %.1f ms | head fwd no-grad %.1f ms | "
              "critic fwd with grad %.1f ms | backward %.1f ms | Adam step %.1f ms\n",
              timing_threads(), b, gather * 1e3, trunk_nograd * 1e3, head_nograd * 1e3, forward_grad * 1e3, backward * 1e3,
              adam_step * 1e3);
}

}  // namespace
}  // namespace skipframe
