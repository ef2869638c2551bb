#pragma once
// Where an update's time goes, by named phase ("critic", "actor", "idm_fit", "relabel", ...),
// without threading a timer through every interface: code marks its phases with ScopedPhase, and
// the marks cost one thread-local load unless a PhaseProfile is active on the thread.
//
// Times are exclusive: a phase opened inside another pauses the outer one, so the phases of one
// measured region add up to its wall time. On the CPU, LibTorch runs each op before returning, so
// wall time per phase is the phase's cost; a CUDA build would have to synchronise at the marks.
//
//   PhaseProfile profile;
//   {
//     ActivePhaseProfile active(profile);
//     ScopedPhase phase("critic");   // everything not otherwise marked below counts as "critic"
//     agent.update(batch, i);        // its own marks: "idm_fit", "actor"
//   }
//   profile.seconds("actor");
#include <map>
#include <string>
#include <vector>

#include "core/util/stopwatch.h"

namespace skipframe {

struct OpenPhase;  // phase_profile.cpp

class PhaseProfile {
 public:
  void add(const std::string& phase, double seconds) { seconds_[phase] += seconds; }
  double seconds(const std::string& phase) const;
  const std::map<std::string, double>& all() const { return seconds_; }
  void clear() { seconds_.clear(); }

 private:
  std::map<std::string, double> seconds_;
};

// Makes `profile` the calling thread's active profile for its lifetime (nesting restores the
// previous one).
class ActivePhaseProfile {
 public:
  explicit ActivePhaseProfile(PhaseProfile& profile);
  ~ActivePhaseProfile();
  ActivePhaseProfile(const ActivePhaseProfile&) = delete;
  ActivePhaseProfile& operator=(const ActivePhaseProfile&) = delete;

 private:
  PhaseProfile* previous_;
  std::vector<OpenPhase>* previous_stack_;
};

// Charges the time until its destruction to `phase` in the thread's active profile, if any.
// `phase` must outlive the object (string literals do).
class ScopedPhase {
 public:
  explicit ScopedPhase(const char* phase);
  ~ScopedPhase();
  ScopedPhase(const ScopedPhase&) = delete;
  ScopedPhase& operator=(const ScopedPhase&) = delete;

 private:
  bool active_ = false;
};

}  // namespace skipframe
