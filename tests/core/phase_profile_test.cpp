#include "core/util/phase_profile.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace skipframe {
namespace {

void nap(int ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); }

TEST(PhaseProfile, RecordsNothingWithoutAnActiveProfile) {
  PhaseProfile profile;
  {
    const ScopedPhase phase("critic");
    nap(1);
  }
  EXPECT_TRUE(profile.all().empty());
  EXPECT_EQ(profile.seconds("critic"), 0.0);
}

TEST(PhaseProfile, NestedPhasesAreExclusive) {
  PhaseProfile profile;
  Stopwatch wall;
  {
    const ActivePhaseProfile active(profile);
    const ScopedPhase outer("critic");
    {
      const ScopedPhase inner("actor");
      nap(30);
    }
  }
  const double elapsed = wall.seconds();
  EXPECT_GE(profile.seconds("actor"), 0.030);  // a sleep lasts at least its duration
  // Were the outer phase charged the inner one's time too, the two would add up to twice the nap.
  EXPECT_LE(profile.seconds("critic") + profile.seconds("actor"), elapsed);
}

TEST(PhaseProfile, PhasesAccumulateAndTheOuterResumes) {
  PhaseProfile profile;
  {
    const ActivePhaseProfile active(profile);
    const ScopedPhase outer("extra_critic");
    for (int i = 0; i < 3; ++i) {
      const ScopedPhase inner("relabel");
      nap(5);
    }
    nap(20);  // after the inner phases, time goes to the outer one again
  }
  EXPECT_GE(profile.seconds("relabel"), 0.015);
  EXPECT_GE(profile.seconds("extra_critic"), 0.020);
  EXPECT_EQ(profile.all().size(), 2u);
}

TEST(PhaseProfile, ActivationNestsAndRestores) {
  PhaseProfile first, second;
  {
    const ActivePhaseProfile a(first);
    {
      const ActivePhaseProfile b(second);
      const ScopedPhase phase("sample");
    }
    const ScopedPhase phase("critic");
  }
  EXPECT_EQ(second.all().count("sample"), 1u);
  EXPECT_EQ(second.all().count("critic"), 0u);
  EXPECT_EQ(first.all().count("critic"), 1u);
  EXPECT_EQ(first.all().count("sample"), 0u);
}

}  // namespace
}  // namespace skipframe
