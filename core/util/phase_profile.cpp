#include "core/util/phase_profile.h"

namespace skipframe {

// One open phase: its name and the time it has run since it last became the innermost one.
struct OpenPhase {
  const char* name;
  Stopwatch running;
};

namespace {
thread_local PhaseProfile* active_profile = nullptr;
thread_local std::vector<OpenPhase>* open_phases = nullptr;
}  // namespace

double PhaseProfile::seconds(const std::string& phase) const {
  const auto found = seconds_.find(phase);
  return found == seconds_.end() ? 0.0 : found->second;
}

ActivePhaseProfile::ActivePhaseProfile(PhaseProfile& profile)
    : previous_(active_profile), previous_stack_(open_phases) {
  active_profile = &profile;
  open_phases = new std::vector<OpenPhase>();
}

ActivePhaseProfile::~ActivePhaseProfile() {
  delete open_phases;
  active_profile = previous_;
  open_phases = previous_stack_;
}

ScopedPhase::ScopedPhase(const char* phase) {
  if (active_profile == nullptr) return;
  active_ = true;
  if (!open_phases->empty()) {
    // The outer phase pauses: charge what it has run so far.
    OpenPhase& outer = open_phases->back();
    active_profile->add(outer.name, outer.running.seconds());
  }
  open_phases->push_back(OpenPhase{phase, Stopwatch()});
}

ScopedPhase::~ScopedPhase() {
  if (!active_ || active_profile == nullptr || open_phases->empty()) return;
  const OpenPhase& inner = open_phases->back();
  active_profile->add(inner.name, inner.running.seconds());
  open_phases->pop_back();
  if (!open_phases->empty()) open_phases->back().running.restart();  // the outer phase resumes
}

}  // namespace skipframe
