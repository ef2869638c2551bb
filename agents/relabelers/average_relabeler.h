#pragma once
// `average` (Hashimoto & Tsuruoka 2021): each skipped-frame transition is labelled with its
// window's average action (buffers/window_average.h). Model-free.
// `average_aux`: the same labels on an agent that also trains the IDM as an auxiliary loss on its
// encoder, as the reference's SAC+avg runs did (method sac_avg_aux): it separates the labels'
// effect from the auxiliary loss's.
#include "agents/api/inverse_dynamics_agent.h"
#include "agents/api/relabeler.h"

namespace skipframe {

class AverageRelabeler : public Relabeler {
 public:
  explicit AverageRelabeler(bool auxiliary_idm) : auxiliary_idm_(auxiliary_idm) {}

  std::string name() const override { return auxiliary_idm_ ? "average_aux" : "average"; }
  RelabelerNeeds needs() const override;
  void bind(Agent& agent, const std::string& agent_name) override;
  Metrics fit(const TransitionBatch& canonical) override;
  int extra_fits_per_update() const override { return inverse_dynamics_ ? inverse_dynamics_->idm_steps_per_update() - 1 : 0; }
  void label(TransitionBatch& skipped) override;
  // average_aux's labels are average's.
  std::string probe_name() const override { return auxiliary_idm_ ? std::string() : name(); }

 private:
  bool auxiliary_idm_;
  InverseDynamicsAgent* inverse_dynamics_ = nullptr;
};

}  // namespace skipframe
