#pragma once
// The Agent seam, as the trainer sees it. Deliberately free of LibTorch types so that the trainer,
// the buffers and the command-line plumbing compile without torch headers; torch-based agents
// implement it in agents/ (docs/extending.md shows a new one, DrQ, built from SAC's parts).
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

class Agent {
 public:
  virtual ~Agent() = default;

  // An action in [-1, 1]^|A| (DMC's bounds) for one observation of the batch layout; pixel frames
  // at their stored size (the agent applies its evaluation transform, a center crop).
  virtual std::vector<double> act(const Observation& observation, ActMode mode) = 0;

  // One full update on canonical (D1) data: the IDM step when the agent carries one (it shares the
  // batch's augmentation, as the reference does), the critic, and on their schedules the actor,
  // the temperature and the targets. The schedules test `update_index % freq == 0`; the reference
  // passes its policy-step counter here. Returns metrics on updates the agent's metrics_interval
  // selects (each costs a device sync) and an empty map otherwise.
  virtual Metrics update(const TransitionBatch& batch, std::int64_t update_index) = 0;

  // One critic-only update (no actor, temperature, IDM or target update): the extra updates drawn
  // from D2 with pseudo-actions filled in, or from D1 for the plain baseline. Returns metrics
  // ("critic_loss", ...) on the same interval, counted in critic updates.
  virtual Metrics update_critic(const TransitionBatch& batch) = 0;

  // Every metric name update() can return, and those update_critic() can: train.csv has one
  // column per name, the critic-only updates' under "extra_" + name (the trainer refuses a metric
  // no agent or relabeler declared, rather than drop it).
  virtual std::vector<std::string> metric_names() const = 0;
  virtual std::vector<std::string> critic_metric_names() const = 0;

  // Everything needed to continue training (networks, optimizers, temperature, counters).
  virtual void save(const std::string& path) const = 0;
  virtual void load(const std::string& path) = 0;
};

}  // namespace skipframe
