#pragma once
// The Agent seam, as the trainer sees it. Deliberately free of LibTorch types so that the trainer,
// the buffers and the command-line plumbing compile without torch headers; torch-based agents
// implement it in agents/ (see docs/new_agent.md).
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "buffers/transition_batch.h"

namespace skipframe {

// Scalar diagnostics of one update, e.g. {"critic_loss": 0.3, "alpha": 0.1}.
using Metrics = std::map<std::string, double>;

enum class ActMode {
  Sample,  // stochastic action for acting during training
  Mean,    // deterministic (mean) action for evaluation
};

// One observation as the agent sees it: the same layout as one row of a TransitionBatch.
struct Observation {
  ObservationKind kind = ObservationKind::States;
  std::vector<std::uint8_t> pixels;  // [F*3, H, W]
  std::vector<float> states;         // [F*state_dim]
};

class Agent {
 public:
  virtual ~Agent() = default;

  virtual std::vector<double> act(const Observation& observation, ActMode mode) = 0;

  // One full update on canonical (D1) data: critic, and on its schedule actor, temperature and
  // targets. `update_index` counts full updates since training began (the schedules use it).
  virtual Metrics update(const TransitionBatch& batch, std::int64_t update_index) = 0;

  // One critic-only update (no actor, temperature or target update): the extra updates drawn
  // from D2 with pseudo-actions filled in, or from D1 for the plain baseline.
  virtual Metrics update_critic(const TransitionBatch& batch) = 0;

  // Everything needed to continue training (networks, optimizers, temperature, counters).
  virtual void save(const std::string& path) const = 0;
  virtual void load(const std::string& path) = 0;
};

}  // namespace skipframe
