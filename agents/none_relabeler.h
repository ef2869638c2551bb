#pragma once
// `none`: no pseudo-actions. The M extra critic updates come from D1, so that the plain baseline
// gets as many critic updates as the skipped-frame methods (DESIGN.md, "Exact semantics").
#include "agents/relabeler.h"

namespace skipframe {

class NoneRelabeler : public Relabeler {
 public:
  std::string name() const override { return "none"; }
  bool uses_skipped_frames() const override { return false; }
  Metrics fit(const TransitionBatch&, Agent&) override { return {}; }
  // D2 is never used: calling this is a trainer bug (std::logic_error).
  void relabel(TransitionBatch& skipped, Agent& agent) override;
};

}  // namespace skipframe
