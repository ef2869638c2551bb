#include "agents/api/relabeler.h"

#include <stdexcept>

namespace skipframe {

Agent& Relabeler::agent() const {
  if (agent_ == nullptr) throw std::logic_error("relabeler '" + name() + "' was used before bind()");
  return *agent_;
}

Metrics Relabeler::update_critic_on_skipped(TransitionBatch& skipped) {
  label(skipped);
  return agent().update_critic(skipped);
}

}  // namespace skipframe
