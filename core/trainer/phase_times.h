#pragma once
// Where a training run's wall time goes, phase by phase: the trainer adds each phase's seconds
// here and writes them, one row per train.csv row, to timing.csv (seconds since the previous row),
// so the cost of an agent step is measured in the run itself rather than inferred (`skipframe
// report --cost` reads it).
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "core/util/stopwatch.h"

namespace skipframe {

enum class TrainPhase : std::size_t {
  Act,          // the policy's action (none during the seed steps)
  Env,          // K physics steps and the renders the method needs
  Store,        // adding the agent step's frames to the replay store (compression included)
  Label,        // labels computed when their windows close (the oracle relabeler)
  Update,       // sampling and the full update plus the M critic-only updates
  IdmPretrain,  // the IDM's pre-training at the end of the seed steps
  Probe,        // the pseudo-action probe
  Eval,         // evaluation episodes (and their video)
  Checkpoint,   // writing checkpoints
  Count
};

class PhaseTimes {
 public:
  static constexpr std::size_t kPhases = static_cast<std::size_t>(TrainPhase::Count);

  void add(TrainPhase phase, double seconds) { seconds_[static_cast<std::size_t>(phase)] += seconds; }
  double seconds(TrainPhase phase) const { return seconds_[static_cast<std::size_t>(phase)]; }
  double total() const;
  void clear() { seconds_.fill(0.0); }

  // timing.csv's columns: env_step, one "<phase>_s" per phase, then other_s (the rest of the
  // interval: logging, progress lines, episode resets).
  static std::vector<std::string> columns();
  // A row of those columns for an interval of `interval_s` seconds that ended at `env_step`.
  std::vector<double> row(double env_step, double interval_s) const;

 private:
  std::array<double, kPhases> seconds_{};
};

// Adds the seconds of its own lifetime to one phase.
class ScopedPhaseTime {
 public:
  ScopedPhaseTime(PhaseTimes& times, TrainPhase phase) : times_(times), phase_(phase) {}
  ~ScopedPhaseTime() { times_.add(phase_, watch_.seconds()); }
  ScopedPhaseTime(const ScopedPhaseTime&) = delete;
  ScopedPhaseTime& operator=(const ScopedPhaseTime&) = delete;

 private:
  PhaseTimes& times_;
  TrainPhase phase_;
  Stopwatch watch_;
};

}  // namespace skipframe
