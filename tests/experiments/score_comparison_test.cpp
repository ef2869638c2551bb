// The probability of improvement and its stratified bootstrap interval (experiments/report/score_comparison.h),
// on scores whose answers can be counted by hand.
#include "experiments/report/score_comparison.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace skipframe {
namespace {

TEST(ScoreComparison, ProbabilityOfImprovementCountsWinsAndHalfTies) {
  EXPECT_DOUBLE_EQ(probability_of_improvement({3, 1}, {2, 2}), 0.5);  // 3 beats both 2s, 1 neither
  EXPECT_DOUBLE_EQ(probability_of_improvement({2, 3}, {1}), 1.0);
  EXPECT_DOUBLE_EQ(probability_of_improvement({1}, {2, 3}), 0.0);
  EXPECT_DOUBLE_EQ(probability_of_improvement({1}, {1}), 0.5);
  EXPECT_DOUBLE_EQ(probability_of_improvement({600, 400}, {300, 500, 700}), 3.0 / 6.0);
  EXPECT_THROW(probability_of_improvement({}, {1}), std::invalid_argument);
}

TEST(ScoreComparison, QuantileInterpolatesBetweenOrderStatistics) {
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 0.25), 1.75);  // numpy.percentile(x, 25)
  EXPECT_DOUBLE_EQ(quantile({7}, 0.975), 7.0);
  EXPECT_THROW(quantile({}, 0.5), std::invalid_argument);
}

TEST(ScoreComparison, OverTasksIsTheMeanAndTheIntervalComesFromRedrawnSeeds) {
  // Task 1: X always wins (1); task 2: X's seeds 0 and 1 around Y's 0.5 (0.5).
  const std::vector<PairedScores> tasks = {{{10, 11}, {1, 2}}, {{0, 1}, {0.5}}};
  const ImprovementEstimate estimate = average_probability_of_improvement(tasks, 4000, 7);
  EXPECT_EQ(estimate.tasks, 2);
  EXPECT_DOUBLE_EQ(estimate.probability, 0.75);
  // Task 1 stays 1 under every redraw; task 2 becomes 0, 0.5 or 1 (1/4, 1/2, 1/4): the over-tasks
  // value 0.5, 0.75 or 1, and with 4000 draws both ends fall inside the 2.5% tails.
  EXPECT_DOUBLE_EQ(estimate.low, 0.5);
  EXPECT_DOUBLE_EQ(estimate.high, 1.0);
  // The same generator seed gives the same interval; one seed per side leaves nothing to redraw.
  const ImprovementEstimate again = average_probability_of_improvement(tasks, 4000, 7);
  EXPECT_EQ(again.low, estimate.low);
  EXPECT_EQ(again.high, estimate.high);
  const ImprovementEstimate single = average_probability_of_improvement({{{3}, {2}}, {{1}, {2}}});
  EXPECT_DOUBLE_EQ(single.probability, 0.5);
  EXPECT_DOUBLE_EQ(single.low, 0.5);
  EXPECT_DOUBLE_EQ(single.high, 0.5);
  EXPECT_THROW(average_probability_of_improvement({}), std::invalid_argument);
  EXPECT_THROW(average_probability_of_improvement({{{1}, {}}}), std::invalid_argument);
}

}  // namespace
}  // namespace skipframe
