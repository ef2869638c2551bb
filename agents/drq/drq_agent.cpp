// `drq` (Kostrikov, Yarats & Fergus 2020, "Image Augmentation Is All You Need"): SAC whose TD
// target is averaged over K augmentations of next_obs and whose Q loss is averaged over M
// augmentations of obs, K = M = 2 by default as in DrQ. Everything else, the IDM included, is
// SacAgent's: only critic_step() differs. Methods drq and drq_idm use DrQ's random shift (pad 4).
#include <torch/torch.h>

#include <algorithm>

#include "agents/api/method_spec.h"
#include "agents/nn/metrics_collector.h"
#include "agents/sac/sac_agent.h"
#include "agents/sac/sac_losses.h"

namespace skipframe {
namespace {

struct DrqConfig {
  SacConfig sac;
  int target_augmentations = 2;  // DrQ's K: draws of next_obs averaged in the TD target
  int q_augmentations = 2;       // DrQ's M: draws of obs averaged in the Q loss
};

const SettingsTable<DrqConfig>& drq_settings() {
  static const SettingsTable<DrqConfig> table = [] {
    SettingsTable<DrqConfig> t("agent setting");
    t.include(sac_settings(), &DrqConfig::sac);
    t.add("target_augmentations", &DrqConfig::target_augmentations, 1, 16,
          "DrQ's K: augmentations of next_obs whose TD targets are averaged");
    t.add("q_augmentations", &DrqConfig::q_augmentations, 1, 16, "DrQ's M: augmentations of obs whose Q losses are averaged");
    return t;
  }();
  return table;
}

class DrqAgent : public SacAgent {
 public:
  DrqAgent(const AgentContext& context, const DrqConfig& config)
      : SacAgent(context, config.sac), k_(config.target_augmentations), m_(config.q_augmentations) {
    if (config.sac.inverse_dynamics && config.sac.idm_update != "sequential") {
      usage_error("agent drq: idm_update = '{}' is not supported: its IDM step runs before the averaged critic step "
                  "(idm_update = sequential)", config.sac.idm_update);
    }
  }

 protected:
  bool critic_step_is_sac() const override { return false; }

  void critic_step(const TransitionBatch& batch, const Inputs& first, MetricsCollector& metrics) override {
    // Draw 0 is update()'s own (the actor step reads its obs); draws 1.. are fresh.
    std::vector<Inputs> draws = {first};
    while (static_cast<int>(draws.size()) < std::max(k_, m_)) draws.push_back(inputs(batch, Transform::Augment, true));
    const std::int64_t b = first.reward.size(0);
    const auto stacked = [&draws](int count, torch::Tensor Inputs::*field) {
      if (count == 1) return draws[0].*field;  // as it is (its NHWC layout included)
      std::vector<torch::Tensor> parts;
      for (int i = 0; i < count; ++i) parts.push_back(draws[i].*field);
      return torch::cat(parts, 0);
    };
    // One pass over all K next_obs draws: y = mean_k target(s'_k), [B, 1].
    const torch::Tensor target =
        td_target(stacked(k_, &Inputs::next_obs), first.reward.repeat({k_, 1}), first.not_done.repeat({k_, 1}),
                  noise(k_ * b))
            .view({k_, b, 1})
            .mean(0);
    // One pass over all M obs draws against the same target: the mean of the M losses.
    const auto [q1, q2] = online_critic().q(online_critic().encoder->forward(stacked(m_, &Inputs::obs)),
                                            first.action.repeat({m_, 1}));
    const torch::Tensor loss = critic_loss(q1, q2, target.repeat({m_, 1}));
    step_critic(loss);
    count_critic_update();
    metrics.add("critic_loss", loss);
    metrics.add("critic_q1", q1.mean());
    metrics.add("critic_target_q", target.mean());
  }

 private:
  int k_, m_;
};

const AgentRegistration registration{
    "drq", [] { return drq_settings().describe(); },
    [](const AgentContext& context, const AgentBuildOptions& options) {
      DrqConfig config = drq_settings().from_map(options.settings);
      config.sac.inverse_dynamics = options.relabeler_needs.inverse_dynamics;
      return std::make_unique<DrqAgent>(context, config);
    },
    1.75, 20};  // bench update from states: drq 186 ms against sac's 108 per agent step
const MethodRegistration drq{{"drq", "drq", "random_shift", "none", 1, "DrQ: targets and Q losses averaged over augmentations (K = M = 2)"}, 100};
const MethodRegistration drq_idm{{"drq_idm", "drq", "random_shift", "idm", 1, "DrQ with skipped frames and IDM pseudo-actions"}, 110};

}  // namespace
}  // namespace skipframe
