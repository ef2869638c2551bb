#pragma once
// The Relabeler seam: how skipped-frame (D2) transitions get an action.
//
//   none     extra critic updates come from D1; D2 is not used
//   average  the window average ((K-l) a_t + l a_{t+K}) / K of prior work
//   idm      an inverse dynamics model trained on D1 (the paper), optionally only as an auxiliary
//            loss while extra updates still come from D1 (the sac_idm_aux ablation)
//
// Torch-free at this level; implementations that need the agent's encoder live in agents/.
#include <string>

#include "agents/agent.h"

namespace skipframe {

class Relabeler {
 public:
  virtual ~Relabeler() = default;
  virtual std::string name() const = 0;

  // Whether the extra critic updates are drawn from D2 (true) or from D1 (false).
  virtual bool uses_skipped_frames() const = 0;

  // Whether the agent must carry (and train in every update()) an inverse dynamics model: idm and
  // idm_aux. make_method builds the agent accordingly.
  virtual bool needs_inverse_dynamics() const { return false; }

  // One step of the relabeler's model, if any, on a canonical batch, outside the agent's update:
  // the pre-training on the seed data (the reference's update_dynamics_only). During training the
  // agent's update() already takes one such step on its own D1 batch (it shares that batch's
  // augmentation, as the reference does), so call fit() per step only for extra model steps.
  // Returns its diagnostics, e.g. {"idm_loss": ...}; empty for model-free relabelers.
  virtual Metrics fit(const TransitionBatch& canonical, Agent& agent) = 0;

  // Fills skipped.actions with pseudo-actions for a D2 batch.
  virtual void relabel(TransitionBatch& skipped, Agent& agent) = 0;

  // One extra critic-only update on a D2 batch: relabel(), then agent.update_critic(). Relabelers
  // whose labels come from the agent's own encoder override it to share the encoder passes with
  // the critic update (same numbers, fewer passes). skipped.actions holds the labels afterwards.
  virtual Metrics update_critic_on_skipped(TransitionBatch& skipped, Agent& agent) {
    relabel(skipped, agent);
    return agent.update_critic(skipped);
  }
};

}  // namespace skipframe
