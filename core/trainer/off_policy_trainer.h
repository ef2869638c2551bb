#pragma once
// OffPolicyTrainer: the loop every method shares. It knows the Env, ActionRepeat, ReplayStore,
// Agent and Relabeler interfaces and never a concrete agent.
//
// Per agent step: act (uniformly at random during the seed steps, then the agent's sampled
// action), repeat it K times, store every env step, and once the seed steps are over run one full
// update on a D1 batch plus M critic-only updates, on D2 batches with pseudo-actions when the
// relabeler uses skipped frames, on fresh D1 batches otherwise. When the seed steps end and the
// relabeler needs an inverse dynamics model, it is pre-trained on the seed data first, as the
// reference code does. Evaluation: at env step 0, every eval_every env steps, and at the end.
// Everything is counted and logged in env steps.
#include <filesystem>

#include "agents/agent.h"
#include "agents/relabeler.h"
#include "core/trainer/trainer_settings.h"
#include "envs/dmc_env.h"

namespace skipframe {

struct TrainingSummary {
  double final_eval_return = 0.0;
  double best_eval_return = 0.0;
  std::int64_t env_steps = 0;
  std::int64_t agent_steps = 0;
  std::int64_t updates = 0;  // full updates + extra critic updates
  double wall_s = 0.0;
};

// Fills every "auto" field (action repeat, frame stack, D2 capacity, M, IDM pre-training) from the
// task and the method.
TrainerSettings resolve_trainer_settings(TrainerSettings settings, const EnvSpec& spec, int method_extra_updates);

// Checks that resolved settings can run (UsageError naming the key and what it allows).
void check_trainer_settings(const TrainerSettings& settings, const EnvSpec& spec, bool uses_skipped_frames);

EnvOptions env_options_for(const TrainerSettings& settings);

class OffPolicyTrainer {
 public:
  // `settings` must be resolved; `run_dir` must exist. Writes eval.csv, train.csv, summary.json.
  OffPolicyTrainer(const TrainerSettings& settings, Agent& agent, Relabeler& relabeler,
                   const std::filesystem::path& run_dir);
  TrainingSummary run();

 private:
  TrainerSettings settings_;
  Agent& agent_;
  Relabeler& relabeler_;
  std::filesystem::path run_dir_;
};

}  // namespace skipframe
