#include "agents/idm_relabeler.h"

#include "agents/inverse_dynamics_agent.h"

namespace skipframe {

Metrics IdmRelabeler::fit(const TransitionBatch& canonical, Agent& agent) {
  return inverse_dynamics_of(agent, name()).fit_inverse_dynamics(canonical);
}

void IdmRelabeler::relabel(TransitionBatch& skipped, Agent& agent) {
  inverse_dynamics_of(agent, name()).infer_pseudo_actions(skipped);
}

Metrics IdmRelabeler::update_critic_on_skipped(TransitionBatch& skipped, Agent& agent) {
  return inverse_dynamics_of(agent, name()).update_critic_with_inferred_actions(skipped);
}

}  // namespace skipframe
