#pragma once
// NullAgent: an Agent that learns nothing and declares no metrics, for tests of the parts around
// agents (the probe, the model-free relabelers, a pairing the relabeler refuses).
#include <string>
#include <vector>

#include "agents/api/agent.h"

namespace skipframe::testing {

class NullAgent : public Agent {
 public:
  std::vector<double> act(const Observation&, ActMode) override { return {0.0}; }
  Metrics update(const TransitionBatch&, std::int64_t) override { return {}; }
  Metrics update_critic(const TransitionBatch&) override { return {}; }
  std::vector<std::string> metric_names() const override { return {}; }
  std::vector<std::string> critic_metric_names() const override { return {}; }
  void save(const std::string&) const override {}
  void load(const std::string&) override {}
};

}  // namespace skipframe::testing
