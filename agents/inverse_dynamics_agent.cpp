#include "agents/inverse_dynamics_agent.h"

#include "core/errors.h"

namespace skipframe {

InverseDynamicsAgent& inverse_dynamics_of(Agent& agent, const std::string& relabeler) {
  auto* idm_agent = dynamic_cast<InverseDynamicsAgent*>(&agent);
  if (idm_agent == nullptr || !idm_agent->has_inverse_dynamics()) {
    usage_error("relabeler '{}' needs an agent that carries an inverse dynamics model; build the agent with "
                "make_method(), which enables the model for this relabeler",
                relabeler);
  }
  return *idm_agent;
}

}  // namespace skipframe
