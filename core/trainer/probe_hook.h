#pragma once
// ProbeHook: the pseudo-action probe (core/trainer/pseudo_action_probe.h) as a trainer hook: at
// each evaluation it probes the run's store on its own env, with its own generator stream
// (in_training_probe_seed), so training never sees its draws, and returns the train.csv values
// below. It says nothing (its columns stay NaN) while the store cannot be probed.
//
//   probe_env_step
//   probe_<candidate>_{state,pixel,position,velocity,reward}_error   for probe_candidate_names()
//   probe_d1_<candidate>_{state,position,velocity,reward}_error      for probe_d1_candidate_names()
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/trainer/pseudo_action_probe.h"
#include "core/trainer/trainer_hook.h"
#include "envs/physics_replay.h"

namespace skipframe {

// The probe's train.csv columns, in order (also what report/plot --probe read).
std::vector<std::string> probe_columns();

class ProbeHook : public TrainerHook {
 public:
  // `env`: an env of the run's task with its render settings, made on first use.
  ProbeHook(std::function<std::unique_ptr<PhysicsReplay>()> make_env);
  std::vector<std::string> columns() const override { return probe_columns(); }
  std::vector<double> on_evaluation(const TrainerView& view) override;

 private:
  std::function<std::unique_ptr<PhysicsReplay>()> make_env_;
  std::unique_ptr<PhysicsReplay> env_;
};

}  // namespace skipframe
