#pragma once
// `none`: no pseudo-actions. The M extra critic updates come from D1, so that the plain baseline
// gets as many critic updates as the skipped-frame methods (docs/agents.md, "Update counts").
#include "agents/api/relabeler.h"

namespace skipframe {

class NoneRelabeler : public Relabeler {
 public:
  std::string name() const override { return "none"; }
  RelabelerNeeds needs() const override { return {}; }
  void bind(Agent& agent, const std::string&) override { set_agent(agent); }
  // D2 is never used: calling this is a trainer bug (std::logic_error).
  void label(TransitionBatch& skipped) override;
};

}  // namespace skipframe
