// plot --iqm's lines (experiments/report/iqm_curves.h) on returns whose IQM and interval can be
// worked out by hand.
#include "experiments/report/iqm_curves.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/util/errors.h"
#include "experiments/report/score_comparison.h"

namespace skipframe {
namespace {

SeedCurve seed_curve(std::int64_t seed, std::vector<EvalPoint> points, std::int64_t covered) {
  SeedCurve curve;
  curve.seed = seed;
  curve.points = std::move(points);
  curve.covered_env_steps = covered;
  return curve;
}

CurveGroup group(const std::string& task, const std::string& method, std::vector<SeedCurve> seeds) {
  CurveGroup g;
  g.task = task;
  g.method = method;
  g.label = method;
  g.obs = "states";
  g.seeds = std::move(seeds);
  return g;
}

const CurveGroup& line_named(const IqmCurves& curves, const std::string& label) {
  for (const CurveGroup& line : curves.groups) {
    if (line.label == label) return line;
  }
  throw std::runtime_error("no line " + label);
}

TEST(IqmCurves, EachStepIsTheIqmOfNormalisedReturnsWithItsBootstrapInterval) {
  // sac: cartpole-swingup (maximum 1000) 200, 400 at 10k and 600, 800 at 20k; reach-duplo (maximum
  // 250) 50, 100 and 125, 250: normalised 0.2, 0.4 twice at 10k, and 0.6, 0.8, 0.5, 1.0 at 20k.
  std::vector<CurveGroup> runs = {
      group("cartpole-swingup", "sac",
            {seed_curve(1, {{10000, 200}, {20000, 600}}, 20000), seed_curve(2, {{10000, 400}, {20000, 800}}, 20000)}),
      group("reach-duplo", "sac",
            {seed_curve(1, {{10000, 50}, {20000, 125}}, 20000), seed_curve(2, {{10000, 100}, {20000, 250}}, 20000)}),
      // sac_avg: one seed on each task, the reach-duplo one still training at 10k.
      group("cartpole-swingup", "sac_avg", {seed_curve(1, {{10000, 300}, {20000, 500}}, 20000)}),
      group("reach-duplo", "sac_avg", {seed_curve(1, {{10000, 200}}, 10000)}),
      // sac_idm ran cartpole-swingup only: an IQM over other tasks, so no line.
      group("cartpole-swingup", "sac_idm", {seed_curve(1, {{10000, 900}}, 10000)}),
  };
  CurveGroup peer = group("cartpole-swingup", "DrQ-v2", {seed_curve(1, {{10000, 999}}, 10000)});
  peer.reference = true;
  runs.push_back(peer);

  const IqmCurves curves = iqm_curves(runs);
  EXPECT_EQ(curves.tasks, 2);
  ASSERT_EQ(curves.groups.size(), 2u) << "neither a peer's curve nor a method short of a task is a line";
  EXPECT_EQ(curves.groups[0].label, "sac");
  EXPECT_EQ(curves.groups[1].label, "sac_avg");
  for (const CurveGroup& line : curves.groups) {
    EXPECT_EQ(line.task.rfind("IQM across 2 tasks: ", 0), 0u) << line.task;
    EXPECT_NE(line.task.find("cartpole-swingup"), std::string::npos);
    EXPECT_NE(line.task.find("reach-duplo"), std::string::npos);
  }

  const CurveGroup& sac = line_named(curves, "sac");
  EXPECT_EQ(sac.seeds.size(), 4u) << "the legend's n counts every task's seeds";
  const std::vector<CurvePoint> points = curves.summary(sac, 20000);
  ASSERT_EQ(points.size(), 2u);
  // 10k: 0.2, 0.2, 0.4, 0.4 less the lowest and the highest: 0.3. Redrawn, three or four of the
  // four are 0.2 (IQM 0.2) in 5/16 of the draws and 0.4 (IQM 0.4) in 5/16, beyond the 2.5% tails.
  EXPECT_EQ(points[0].env_step, 10000);
  EXPECT_NEAR(points[0].centre, 0.3, 1e-12);
  EXPECT_NEAR(points[0].low, 0.2, 1e-12);
  EXPECT_NEAR(points[0].high, 0.4, 1e-12);
  EXPECT_EQ(points[0].count, 4);
  // 20k: 0.5, 0.6, 0.8, 1.0 -> (0.6 + 0.8) / 2. The least IQM redrawn is 0.55 (reach-duplo's 0.5
  // twice, cartpole-swingup's 0.6 once or twice: 3/16 of the draws), the greatest 0.9 (1.0 twice
  // with 0.8 once or twice: 3/16).
  EXPECT_NEAR(points[1].centre, 0.7, 1e-12);
  EXPECT_NEAR(points[1].low, 0.55, 1e-12);
  EXPECT_NEAR(points[1].high, 0.9, 1e-12);
  EXPECT_EQ(curves.summary(sac, 10000).size(), 1u) << "x_max ends the line";

  // sac_avg: one seed per task, so no band (NaN edges); at 20k reach-duplo's seed has not got there: no point.
  const std::vector<CurvePoint> avg = curves.summary(line_named(curves, "sac_avg"), 20000);
  ASSERT_EQ(avg.size(), 1u);
  EXPECT_NEAR(avg[0].centre, (0.3 + 0.8) / 2, 1e-12);
  EXPECT_TRUE(std::isnan(avg[0].low));
  EXPECT_TRUE(std::isnan(avg[0].high));
}

TEST(IqmCurves, TheBandIsTheBootstrapsPercentilesNotItsRange) {
  // Six seeds on each of two tasks, 0.1 to 0.6 and 0.1 to 0.9 normalised (IQM 0.41): the 2.5th and
  // 97.5th percentiles of the redrawn IQMs lie well inside the least and the greatest IQM a redraw
  // can give (every seed drawn the task's lowest: 0.1; its highest: (3 x 0.6 + 3 x 0.9) / 6 = 0.75).
  std::vector<SeedCurve> cartpole, cheetah;
  for (int seed = 1; seed <= 6; ++seed) {
    cartpole.push_back(seed_curve(seed, {{10000, 100.0 * seed}}, 10000));
    cheetah.push_back(seed_curve(seed, {{10000, 100.0 + 160.0 * (seed - 1)}}, 10000));
  }
  const IqmCurves curves =
      iqm_curves({group("cartpole-swingup", "sac", cartpole), group("cheetah-run", "sac", cheetah)});
  const std::vector<CurvePoint> points = curves.summary(curves.groups.at(0), 10000);
  ASSERT_EQ(points.size(), 1u);
  std::vector<std::vector<double>> scores(2);
  for (int seed = 1; seed <= 6; ++seed) {
    scores[0].push_back(0.1 * seed);
    scores[1].push_back((100.0 + 160.0 * (seed - 1)) / 1000.0);
  }
  const AggregateEstimate expected = interquartile_mean_over_tasks(scores);
  EXPECT_DOUBLE_EQ(points[0].centre, expected.value);
  EXPECT_DOUBLE_EQ(points[0].low, expected.low);
  EXPECT_DOUBLE_EQ(points[0].high, expected.high);
  EXPECT_NEAR(points[0].centre, 0.41, 1e-12);
  EXPECT_GT(points[0].low, 0.1 + 0.05);
  EXPECT_LT(points[0].high, 0.75 - 0.05);
  EXPECT_LT(points[0].low, points[0].centre);
  EXPECT_GT(points[0].high, points[0].centre);
}

TEST(IqmCurves, NoMethodOnEveryTaskIsNothingToDraw) {
  EXPECT_THROW(iqm_curves({group("cartpole-swingup", "sac", {seed_curve(1, {{10000, 1}}, 10000)}),
                           group("cheetah-run", "sac_idm", {seed_curve(1, {{10000, 1}}, 10000)})}),
               UsageError);
}

TEST(IqmCurves, PeersAloneAreNothingToAggregate) {
  CurveGroup peer = group("cartpole-swingup", "DrQ-v2", {seed_curve(1, {{10000, 999}}, 10000)});
  peer.reference = true;
  EXPECT_THROW(iqm_curves({peer}), UsageError);
}

}  // namespace
}  // namespace skipframe
