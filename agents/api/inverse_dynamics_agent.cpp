#include "agents/api/inverse_dynamics_agent.h"

#include "core/util/errors.h"

namespace skipframe {

InverseDynamicsAgent& inverse_dynamics_of(Agent& agent, const std::string& relabeler, const std::string& agent_name) {
  auto* idm_agent = dynamic_cast<InverseDynamicsAgent*>(&agent);
  if (idm_agent == nullptr || !idm_agent->has_inverse_dynamics()) {
    usage_error("relabeler '{}' needs an agent that carries an inverse dynamics model, and agent '{}' {}", relabeler,
                agent_name,
                idm_agent == nullptr ? "cannot carry one" : "was built without one (build it with make_method())");
  }
  return *idm_agent;
}

}  // namespace skipframe
