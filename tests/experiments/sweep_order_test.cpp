// The order a sweep runs its runs in: interrupted ones first, then seed by seed across every
// (task, method, variant), counting the seeds each has already finished.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "experiments/sweep/sweep_plan.h"

namespace skipframe {
namespace {

SweepRun run_of(const std::string& method, int seed, RunState state = RunState::New, const std::string& variant = "") {
  SweepRun run;
  run.plan.prepared.settings.task = "cartpole-swingup";
  run.plan.prepared.settings.method = method;
  run.plan.prepared.settings.seed = seed;
  run.plan.prepared.settings.variant = variant;
  run.plan.run.name = method + (variant.empty() ? "" : "__" + variant) + "__s" + std::to_string(seed);
  run.state = state;
  return run;
}

std::vector<std::string> names(const std::vector<SweepRun>& sweep) {
  std::vector<std::string> result;
  for (const SweepRun& run : sweep) result.push_back(run.plan.run.name);
  return result;
}

TEST(SweepOrder, EveryMethodGetsItsNextSeedBeforeAnyGetsTheOneAfter) {
  // The preset's order: every seed of sac, then every seed of sac_idm.
  std::vector<SweepRun> sweep = {run_of("sac", 1), run_of("sac", 2), run_of("sac", 3),
                                 run_of("sac_idm", 1), run_of("sac_idm", 2), run_of("sac_idm", 3)};
  order_seed_by_seed(sweep);
  EXPECT_EQ(names(sweep), (std::vector<std::string>{"sac__s1", "sac_idm__s1", "sac__s2", "sac_idm__s2", "sac__s3",
                                                    "sac_idm__s3"}));
}

TEST(SweepOrder, InterruptedRunsComeFirstAndFinishedSeedsCount) {
  // sac has finished seeds 1 and 2; sac_idm's seed 1 was interrupted; sac_avg has nothing yet.
  std::vector<SweepRun> sweep = {
      run_of("sac", 1, RunState::Finished), run_of("sac", 2, RunState::Finished), run_of("sac", 3),
      run_of("sac_avg", 1), run_of("sac_avg", 2), run_of("sac_avg", 3),
      run_of("sac_idm", 1, RunState::Interrupted), run_of("sac_idm", 2), run_of("sac_idm", 3)};
  order_seed_by_seed(sweep);
  EXPECT_EQ(names(sweep), (std::vector<std::string>{"sac_idm__s1",                      // interrupted
                                                    "sac__s1", "sac_avg__s1",             // first seeds
                                                    "sac__s2", "sac_avg__s2", "sac_idm__s2",  // second
                                                    "sac__s3", "sac_avg__s3", "sac_idm__s3"}));
  // What runs next: sac_idm's seed 1, then sac_avg's first two seeds before sac's third.
}

TEST(SweepOrder, VariantsAreSeparateGroupsAndOneSeedKeepsThePresetsOrder) {
  std::vector<SweepRun> sweep = {run_of("sac", 1, RunState::New, "K=2"), run_of("sac", 2, RunState::New, "K=2"),
                                 run_of("sac", 1, RunState::New, "K=4"), run_of("sac", 2, RunState::New, "K=4")};
  order_seed_by_seed(sweep);
  EXPECT_EQ(names(sweep), (std::vector<std::string>{"sac__K=2__s1", "sac__K=4__s1", "sac__K=2__s2", "sac__K=4__s2"}));
  std::vector<SweepRun> single = {run_of("sac_idm", 1), run_of("sac", 1), run_of("sac_avg", 1)};
  order_seed_by_seed(single);
  EXPECT_EQ(names(single), (std::vector<std::string>{"sac_idm__s1", "sac__s1", "sac_avg__s1"}));
}

}  // namespace
}  // namespace skipframe
