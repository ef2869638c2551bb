#pragma once
// InverseDynamicsAgent: what the idm relabelers need from an agent that carries an inverse
// dynamics model (IDM) on its critic encoder. Torch-free, like the Agent seam: SacAgent implements
// both, and the relabeler reaches it with a dynamic_cast (inverse_dynamics_of() below).
#include <string>

#include "agents/agent.h"

namespace skipframe {

class InverseDynamicsAgent {
 public:
  virtual ~InverseDynamicsAgent() = default;

  // False when the agent was built without the model (make_method enables it for idm, idm_aux).
  virtual bool has_inverse_dynamics() const = 0;

  // One IDM step on a canonical batch under the training augmentation: MSE to the taken actions,
  // stepping the IDM and (through its own optimizer) the critic encoder. Pre-training uses it.
  virtual Metrics fit_inverse_dynamics(const TransitionBatch& canonical) = 0;

  // Pseudo-actions for a D2 batch into skipped.actions: the IDM on the online critic encoder's
  // features of the center-cropped s and s', without gradient.
  virtual void infer_pseudo_actions(TransitionBatch& skipped) = 0;

  // infer_pseudo_actions() then update_critic(), sharing the encoder passes the two have in common
  // when the training augmentation is deterministic (center crop): the same numbers as the two
  // calls, two encoder forwards fewer. skipped.actions holds the pseudo-actions afterwards.
  virtual Metrics update_critic_with_inferred_actions(TransitionBatch& skipped) = 0;
};

// The agent's InverseDynamicsAgent side, or a UsageError naming `relabeler` when it has no IDM.
InverseDynamicsAgent& inverse_dynamics_of(Agent& agent, const std::string& relabeler);

}  // namespace skipframe
