#pragma once
// `idm` (the paper) and `idm_aux` (its ablation): pseudo-actions from an inverse dynamics model on
// the agent's critic encoder, trained with MSE on D1 inside every agent update (and pre-trained on
// the seed data through fit()). `idm` draws the extra critic updates from D2 with the IDM's labels;
// `idm_aux` trains the IDM only as an auxiliary loss and draws the extra updates from D1.
// Torch-free: the model lives in the agent (InverseDynamicsAgent), whose encoder it shares.
#include "agents/relabeler.h"

namespace skipframe {

class IdmRelabeler : public Relabeler {
 public:
  explicit IdmRelabeler(bool extra_updates_from_skipped_frames) : skipped_(extra_updates_from_skipped_frames) {}

  std::string name() const override { return skipped_ ? "idm" : "idm_aux"; }
  bool uses_skipped_frames() const override { return skipped_; }
  bool needs_inverse_dynamics() const override { return true; }
  Metrics fit(const TransitionBatch& canonical, Agent& agent) override;
  void relabel(TransitionBatch& skipped, Agent& agent) override;
  // Shares the critic update's encoder passes with the inference (InverseDynamicsAgent).
  Metrics update_critic_on_skipped(TransitionBatch& skipped, Agent& agent) override;

 private:
  bool skipped_;
};

}  // namespace skipframe
