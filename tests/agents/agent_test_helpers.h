#pragma once
// Small agents and batches for the agent tests: tiny networks and frames wherever a test does not
// need the real sizes, so that test_agents stays fast.
#include <torch/torch.h>

#include <map>
#include <random>
#include <string>
#include <vector>

#include "agents/api/agent_context.h"
#include "agents/sac/sac_agent.h"
#include "agents/sac/sac_config.h"
#include "buffers/transition_batch.h"

namespace skipframe::testing {

// 40x40 frames cropped to 32: a 4-layer trunk still fits (15, 13, 11, 9).
inline AgentContext small_pixel_context(const std::string& augmentation = "center_crop", int action_dim = 2) {
  AgentContext c;
  c.kind = ObservationKind::Pixels;
  c.channels = 9;
  c.height = 40;
  c.width = 40;
  c.action_dim = action_dim;
  c.augmentation = augmentation;
  c.seed = 7;
  return c;
}

inline AgentContext state_context(int state_dim, int action_dim) {
  AgentContext c;
  c.kind = ObservationKind::States;
  c.channels = state_dim;
  c.action_dim = action_dim;
  c.seed = 7;
  return c;
}

inline SacConfig small_config(bool inverse_dynamics = false) {
  SacConfig c;
  c.hidden_dim = 32;
  c.feature_dim = 16;
  c.conv_filters = 8;
  c.image_size = 32;
  c.idm_hidden_dim = 32;
  c.state_trunk_dim = 32;
  c.inverse_dynamics = inverse_dynamics;
  return c;
}

// A batch with random frames/states, actions, rewards and not_done = 1; D2 window fields filled
// when `skipped`.
inline TransitionBatch random_batch(const AgentContext& c, int batch_size, std::uint32_t seed, bool skipped = false) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  TransitionBatch b;
  b.kind = c.kind;
  b.batch_size = batch_size;
  b.action_dim = c.action_dim;
  b.channels = c.channels;
  if (c.kind == ObservationKind::Pixels) {
    b.height = c.height;
    b.width = c.width;
    const std::size_t n = static_cast<std::size_t>(batch_size) * c.channels * c.height * c.width;
    b.obs_pixels.resize(n);
    b.next_obs_pixels.resize(n);
    for (auto& v : b.obs_pixels) v = static_cast<std::uint8_t>(byte(rng));
    for (auto& v : b.next_obs_pixels) v = static_cast<std::uint8_t>(byte(rng));
  } else {
    b.obs_states.resize(static_cast<std::size_t>(batch_size) * c.channels);
    b.next_obs_states.resize(b.obs_states.size());
    for (auto& v : b.obs_states) v = unit(rng);
    for (auto& v : b.next_obs_states) v = unit(rng);
  }
  b.actions.resize(static_cast<std::size_t>(batch_size) * c.action_dim);
  for (auto& v : b.actions) v = unit(rng);
  b.rewards.resize(batch_size);
  for (auto& v : b.rewards) v = 0.5f * (unit(rng) + 1.0f);
  b.not_done.assign(batch_size, 1.0f);
  if (skipped) {
    b.window_first_actions.resize(b.actions.size());
    b.window_second_actions.resize(b.actions.size());
    for (auto& v : b.window_first_actions) v = unit(rng);
    for (auto& v : b.window_second_actions) v = unit(rng);
    b.window_first_weights.resize(batch_size);
    for (int i = 0; i < batch_size; ++i) b.window_first_weights[i] = static_cast<float>(8 - (1 + i % 7)) / 8.0f;
    // As a store with stored labels hands them out (the oracle relabeler's), drawn after the
    // rest so that every other array is what it was before they existed.
    b.stored_labels.resize(b.actions.size());
    for (auto& v : b.stored_labels) v = unit(rng);
  }
  b.env_steps.resize(batch_size);
  for (int i = 0; i < batch_size; ++i) b.env_steps[i] = i;
  return b;
}

// Named copies of a module's parameters.
inline std::map<std::string, torch::Tensor> snapshot(const torch::nn::Module& module) {
  std::map<std::string, torch::Tensor> out;
  for (const auto& item : module.named_parameters()) out[item.key()] = item.value().detach().clone();
  return out;
}

// Names of the parameters that differ from the snapshot.
inline std::vector<std::string> changed(const std::map<std::string, torch::Tensor>& before,
                                        const torch::nn::Module& module) {
  std::vector<std::string> out;
  for (const auto& item : module.named_parameters()) {
    if (!torch::equal(before.at(item.key()), item.value().detach())) out.push_back(item.key());
  }
  return out;
}

inline double max_abs_diff(const torch::nn::Module& a, const torch::nn::Module& b) {
  const auto pa = a.parameters();
  const auto pb = b.parameters();
  double m = 0.0;
  for (std::size_t i = 0; i < pa.size(); ++i) m = std::max(m, (pa[i] - pb[i]).abs().max().item<double>());
  return m;
}

}  // namespace skipframe::testing
