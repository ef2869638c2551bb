#pragma once
// `idm` (the paper) and `idm_aux` (its ablation): pseudo-actions from an inverse dynamics model on
// the agent's critic encoder, trained with MSE on D1 inside every agent update (and pre-trained on
// the seed data through fit()). `idm` draws the extra critic updates from D2 with the IDM's labels,
// fusing the labelling with the critic update where the encoder passes allow; `idm_aux` trains the
// IDM only as an auxiliary loss and draws the extra updates from D1.
#include "agents/api/inverse_dynamics_agent.h"
#include "agents/api/relabeler.h"

namespace skipframe {

class IdmRelabeler : public Relabeler {
 public:
  explicit IdmRelabeler(bool extra_updates_from_skipped_frames) : skipped_(extra_updates_from_skipped_frames) {}

  std::string name() const override { return skipped_ ? "idm" : "idm_aux"; }
  RelabelerNeeds needs() const override;
  void bind(Agent& agent, const std::string& agent_name) override;
  Metrics fit(const TransitionBatch& canonical) override;
  int extra_fits_per_update() const override { return inverse_dynamics_ ? inverse_dynamics_->idm_steps_per_update() - 1 : 0; }
  // The IDM on the batch (D2, or D1 for the probe's d1 view).
  void label(TransitionBatch& batch) override;
  bool labels_canonical_batches() const override { return true; }
  // One fused pass (InverseDynamicsAgent::update_critic_with_inferred_actions), plus
  // pseudo_action_distance on the updates that return metrics.
  Metrics update_critic_on_skipped(TransitionBatch& skipped) override;
  std::vector<std::string> metric_names() const override;
  // idm_aux's labels, where the probe asks for them, are idm's.
  std::string probe_name() const override { return "idm"; }

 private:
  bool skipped_;
  InverseDynamicsAgent* inverse_dynamics_ = nullptr;
};

}  // namespace skipframe
