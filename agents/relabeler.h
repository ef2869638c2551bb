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

  // Trains the relabeler's model, if any, on a canonical batch (also used for pre-training on the
  // seed data). Returns its diagnostics, e.g. {"idm_loss": ...}; empty for model-free relabelers.
  virtual Metrics fit(const TransitionBatch& canonical, Agent& agent) = 0;

  // Fills skipped.actions with pseudo-actions for a D2 batch.
  virtual void relabel(TransitionBatch& skipped, Agent& agent) = 0;
};

}  // namespace skipframe
