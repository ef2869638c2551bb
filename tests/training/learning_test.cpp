// Learning, not just running: SAC and SAC+IDM from states on cartpole-swingup (K = 8) must reach
// an eval return of 300 within 16,000 env steps. The networks are narrower than the paper's
// (hidden 256) and the seed phase shorter (250 agent steps) so the test fits the suite's budget.
// The budget leaves room because a curve depends on the machine's float rounding (its vector
// kernels): sac_idm's seed 1 first passes 300 at 14,000 env steps on an AVX-512 machine (426;
// 606 at 16,000) where it had by 12,000 on an AVX2 one.
#include <gtest/gtest.h>

#include "experiments/run/training_run.h"
#include "tests/training/run_fixtures.h"

namespace skipframe {
namespace {

Config state_cartpole(const std::string& method) {
  Config config = testing::state_cartpole_run(method, 1, 16000, 2000);
  config.set_int("run.eval_episodes", 3);
  config.set_int("train.seed_agent_steps", 250);
  config.set_int("agent.hidden_dim", 256);
  return config;
}

class StateLearning : public ::testing::TestWithParam<std::string> {};

TEST_P(StateLearning, ReachesThreeHundredOnCartpoleSwingup) {
  const auto dir = testing::fresh_run_dir("learning_" + GetParam());
  const TrainingSummary summary = execute_run(prepare_run(state_cartpole(GetParam())), dir);
  EXPECT_EQ(summary.env_steps, 16000);
  // A random policy scores about 140 here (the eval at env step 0).
  EXPECT_GE(summary.best_eval_return, 300.0) << "eval curve in " << (dir / "eval.csv").string();
}

INSTANTIATE_TEST_SUITE_P(Methods, StateLearning, ::testing::Values("sac", "sac_idm"));

}  // namespace
}  // namespace skipframe
