#pragma once
// TrainerHook: a diagnostic that runs inside a training run without living in the loop. The
// trainer calls each hook at every evaluation step (before that step's train.csv row) and writes
// what it returns into its own train.csv columns, NaN on the other rows; the time it takes is
// timing.csv's probe_s. The pseudo-action probe is one (core/trainer/probe_hook.h).
#include <cstdint>
#include <string>
#include <vector>

#include "agents/api/agent.h"
#include "agents/api/relabeler.h"
#include "core/trainer/trainer_settings.h"

namespace skipframe {

class ReplayStore;

// What a hook may look at: the run's settings, store, agent and relabeler, at an env step.
struct TrainerView {
  const TrainerSettings& settings;
  ReplayStore& store;
  Agent& agent;
  Relabeler& relabeler;
  std::int64_t env_steps;
};

class TrainerHook {
 public:
  virtual ~TrainerHook() = default;
  // The train.csv columns it fills, fixed for the run.
  virtual std::vector<std::string> columns() const = 0;
  // One value per column at an evaluation step; an empty vector when it has nothing to say there
  // (its columns stay NaN on that row).
  virtual std::vector<double> on_evaluation(const TrainerView& view) = 0;
};

}  // namespace skipframe
