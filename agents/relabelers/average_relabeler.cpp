#include "agents/relabelers/average_relabeler.h"

#include "agents/api/method_spec.h"
#include "agents/api/relabeler_registry.h"
#include "buffers/window_average.h"
#include "core/util/phase_profile.h"

namespace skipframe {

RelabelerNeeds AverageRelabeler::needs() const {
  RelabelerNeeds needs;
  needs.skipped_frames = true;
  needs.inverse_dynamics = auxiliary_idm_;
  return needs;
}

void AverageRelabeler::bind(Agent& agent, const std::string& agent_name) {
  set_agent(agent);
  if (auxiliary_idm_) inverse_dynamics_ = &inverse_dynamics_of(agent, name(), agent_name);
}

Metrics AverageRelabeler::fit(const TransitionBatch& canonical) {
  return inverse_dynamics_ != nullptr ? inverse_dynamics_->fit_inverse_dynamics(canonical) : Metrics{};
}

void AverageRelabeler::label(TransitionBatch& skipped) {
  const ScopedPhase phase("relabel");
  window_average_actions(skipped, skipped.actions);
}

static const RelabelerRegistration average{"average", [](const RelabelerSettings&) { return std::make_unique<AverageRelabeler>(false); }, {}, 20};
static const RelabelerRegistration average_aux{"average_aux", [](const RelabelerSettings&) { return std::make_unique<AverageRelabeler>(true); }, {}, 25};
static const MethodRegistration sac_avg_aux{{"sac_avg_aux", "sac", "center_crop", "average_aux", 1, "window-average labels on an agent that also trains the IDM auxiliary loss (the reference's SAC+avg)"}, 45};

}  // namespace skipframe
