// The rate a run's ETA comes from: the learning phase's own once it has begun.
#include "core/util/progress_rate.h"

#include <gtest/gtest.h>

#include <cmath>

namespace skipframe {
namespace {

TEST(ProgressRate, UnknownBeforeAnyStep) {
  ProgressRate rate(0);
  EXPECT_EQ(rate.steps_per_second(), 0.0);
  EXPECT_TRUE(std::isinf(rate.seconds_until(100000)));
  rate.observe(0, 5.0, false);
  EXPECT_TRUE(std::isinf(rate.seconds_until(100000)));
}

TEST(ProgressRate, SeedPhaseUsesTheRateSinceTheStart) {
  ProgressRate rate(0);
  rate.observe(500, 5.0, false);
  EXPECT_DOUBLE_EQ(rate.steps_per_second(), 100.0);
  EXPECT_DOUBLE_EQ(rate.seconds_until(1000), 5.0);
}

TEST(ProgressRate, OnceLearningStartsOnlyItsStepsCount) {
  ProgressRate rate(0);
  rate.observe(1000, 10.0, false);  // seed phase: 100 env steps/s
  rate.observe(1004, 10.4, true);   // the first update
  rate.observe(2004, 110.4, true);  // learning: 10 env steps/s
  EXPECT_DOUBLE_EQ(rate.steps_per_second(), 10.0);
  EXPECT_DOUBLE_EQ(rate.seconds_until(100004), 9800.0);
  // Averaged since the start it would be 2004 / 110.4 = 18 env steps/s: an ETA near half the truth.
}

TEST(ProgressRate, TheFirstLearningObservationFallsBackToTheWholeRate) {
  ProgressRate rate(0);
  rate.observe(1000, 10.0, true);  // no interval of learning yet
  EXPECT_DOUBLE_EQ(rate.steps_per_second(), 100.0);
}

TEST(ProgressRate, AResumedRunCountsFromItsCheckpoint) {
  ProgressRate rate(30000);
  rate.observe(30000, 0.0, true);
  rate.observe(30200, 20.0, true);
  EXPECT_DOUBLE_EQ(rate.steps_per_second(), 10.0);
  EXPECT_DOUBLE_EQ(rate.seconds_until(100000), 6980.0);
  EXPECT_DOUBLE_EQ(rate.seconds_until(30000), 0.0);  // past the target: nothing left
}

}  // namespace
}  // namespace skipframe
