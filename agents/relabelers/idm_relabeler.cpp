#include "agents/relabelers/idm_relabeler.h"

#include <stdexcept>

#include "agents/api/relabeler_registry.h"
#include "buffers/window_average.h"

namespace skipframe {

RelabelerNeeds IdmRelabeler::needs() const {
  RelabelerNeeds needs;
  needs.skipped_frames = skipped_;
  needs.inverse_dynamics = true;
  return needs;
}

void IdmRelabeler::bind(Agent& agent, const std::string& agent_name) {
  set_agent(agent);
  inverse_dynamics_ = &inverse_dynamics_of(agent, name(), agent_name);
}

Metrics IdmRelabeler::fit(const TransitionBatch& canonical) {
  if (inverse_dynamics_ == nullptr) throw std::logic_error("relabeler '" + name() + "' was used before bind()");
  return inverse_dynamics_->fit_inverse_dynamics(canonical);
}

void IdmRelabeler::label(TransitionBatch& batch) {
  if (inverse_dynamics_ == nullptr) throw std::logic_error("relabeler '" + name() + "' was used before bind()");
  inverse_dynamics_->infer_pseudo_actions(batch);
}

Metrics IdmRelabeler::update_critic_on_skipped(TransitionBatch& skipped) {
  if (inverse_dynamics_ == nullptr) throw std::logic_error("relabeler '" + name() + "' was used before bind()");
  Metrics metrics = inverse_dynamics_->update_critic_with_inferred_actions(skipped);
  if (!metrics.empty()) metrics["pseudo_action_distance"] = mean_distance_to_window_average(skipped);
  return metrics;
}

std::vector<std::string> IdmRelabeler::metric_names() const {
  return skipped_ ? std::vector<std::string>{"pseudo_action_distance"} : std::vector<std::string>{};
}

static const RelabelerRegistration idm{"idm", [](const RelabelerSettings&) { return std::make_unique<IdmRelabeler>(true); }, {}, 30};
static const RelabelerRegistration idm_aux{"idm_aux", [](const RelabelerSettings&) { return std::make_unique<IdmRelabeler>(false); }, {}, 40};

}  // namespace skipframe
