#pragma once
// `average` (Hashimoto & Tsuruoka 2021): a skipped-frame transition u = t + l straddles a_t for
// K - l env steps and a_{t+K} for l, so its pseudo-action is the window mean
// ((K - l) a_t + l a_{t+K}) / K = w a_t + (1 - w) a_{t+K} with the batch's w = (K - l) / K.
// Model-free and torch-free.
#include "agents/relabeler.h"

namespace skipframe {

class AverageRelabeler : public Relabeler {
 public:
  std::string name() const override { return "average"; }
  bool uses_skipped_frames() const override { return true; }
  Metrics fit(const TransitionBatch&, Agent&) override { return {}; }
  void relabel(TransitionBatch& skipped, Agent& agent) override;
};

// The window average into batch.actions; throws std::invalid_argument when the window arrays are
// missing or mis-sized (a D1 batch).
void fill_window_average_actions(TransitionBatch& batch);

}  // namespace skipframe
