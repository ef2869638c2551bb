#pragma once
// InverseDynamicsAgent: what the relabelers that use an inverse dynamics model (idm, idm_aux,
// average_aux) need from an agent that carries one on its critic encoder. Torch-free, like the
// Agent seam: SacAgent (and so DrqAgent) implements both; a relabeler reaches it once, in bind(),
// through inverse_dynamics_of().
#include <string>

#include "agents/api/agent.h"

namespace skipframe {

class InverseDynamicsAgent {
 public:
  virtual ~InverseDynamicsAgent() = default;

  // False when the agent was built without the model (make_method asks for it when the
  // relabeler's needs() say so).
  virtual bool has_inverse_dynamics() const = 0;

  // IDM steps per agent step (agent.idm_updates): update() takes one, the relabeler the others.
  virtual int idm_steps_per_update() const = 0;

  // One IDM step on a canonical batch under the training augmentation: MSE to the taken actions,
  // stepping the IDM and (through its own optimizer) the critic encoder. Pre-training and the
  // extra steps of agent.idm_updates use it.
  virtual Metrics fit_inverse_dynamics(const TransitionBatch& canonical) = 0;

  // Pseudo-actions for a batch into batch.actions: the IDM on the online critic encoder's
  // features of the center-cropped s and s', without gradient.
  virtual void infer_pseudo_actions(TransitionBatch& batch) = 0;

  // infer_pseudo_actions() then update_critic(), sharing the encoder passes the two have in common
  // when the training augmentation is deterministic (center crop): the same numbers as the two
  // calls, two encoder forwards fewer. skipped.actions holds the pseudo-actions afterwards on
  // the updates that return metrics (the only ones that read them).
  virtual Metrics update_critic_with_inferred_actions(TransitionBatch& skipped) = 0;
};

// The agent's InverseDynamicsAgent side, or a UsageError naming the relabeler and the agent when
// it has none.
InverseDynamicsAgent& inverse_dynamics_of(Agent& agent, const std::string& relabeler, const std::string& agent_name);

}  // namespace skipframe
