// Reading run directories and peers' score files, grouping seeds, and the statistic over seeds at
// an env step (last evaluation at or before the step; mean and population std; unfinished seeds
// left out and counted).
#include "experiments/report/run_results.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "core/util/errors.h"
#include "experiments/report/reference_curves.h"
#include "tests/report_test_support.h"
#include "tests/run_directory_writer.h"

namespace skipframe {
namespace {

namespace fs = std::filesystem;
using testing::FakeRun;
using testing::write_fake_run;

fs::path fresh_dir(const std::string& name) { return testing::fresh_directory("skipframe_results_" + name); }

FakeRun seed_run(std::int64_t seed, std::vector<std::pair<std::int64_t, double>> evaluations) {
  FakeRun run;
  run.seed = seed;
  run.evaluations = std::move(evaluations);
  return run;
}

// Three seeds evaluated at 0, 50k and 100k with returns chosen so the statistics are easy sums.
fs::path three_seed_sweep(const std::string& name) {
  const fs::path dir = fresh_dir(name);
  write_fake_run(dir / "seed1", seed_run(1, {{0, 10}, {50000, 100}, {100000, 300}}));
  write_fake_run(dir / "seed2", seed_run(2, {{0, 20}, {50000, 200}, {100000, 500}}));
  write_fake_run(dir / "seed3", seed_run(3, {{0, 30}, {50000, 600}, {100000, 700}}));
  return dir;
}

std::string message_of(const std::function<void()>& action) { return testing::usage_error_message(action); }

TEST(RunResults, LoadsConfigKeysAndTheEvalCurve) {
  const fs::path dir = fresh_dir("load");
  FakeRun fake = seed_run(7, {{10000, 55.5}, {0, 1.25}});  // out of order on purpose
  fake.task = "ball_in_cup-catch";
  fake.method = "sac_idm";
  fake.obs = "states";
  fake.action_repeat = 4;
  fake.variant = "K=4";
  fake.finished_env_steps = 10000;
  write_fake_run(dir, fake);
  const RunResult run = load_run(dir);
  EXPECT_EQ(run.task, "ball_in_cup-catch");
  EXPECT_EQ(run.method, "sac_idm");
  EXPECT_EQ(run.obs, "states");
  EXPECT_EQ(run.seed, 7);
  EXPECT_EQ(run.action_repeat, 4);
  EXPECT_EQ(run.variant, "K=4");
  ASSERT_EQ(run.evaluations.size(), 2u);
  EXPECT_EQ(run.evaluations[0].env_step, 0);  // sorted by env step
  EXPECT_DOUBLE_EQ(run.evaluations[0].episode_return, 1.25);
  EXPECT_DOUBLE_EQ(run.evaluations[1].episode_return, 55.5);
  ASSERT_TRUE(run.finished_env_steps.has_value());
  EXPECT_EQ(*run.finished_env_steps, 10000);
}

TEST(RunResults, MeanAndPopulationStdOverSeedsAtRequestedSteps) {
  const std::vector<CurveGroup> groups = group_runs(load_runs({three_seed_sweep("aggregate")}));
  ASSERT_EQ(groups.size(), 1u);
  const CurveGroup& group = groups[0];
  EXPECT_EQ(group.seeds.size(), 3u);

  const SeedStatistic at_100k = statistic_at(group, 100000);  // 300, 500, 700
  EXPECT_EQ(at_100k.count, 3);
  EXPECT_EQ(at_100k.total, 3);
  EXPECT_DOUBLE_EQ(at_100k.mean, 500.0);
  EXPECT_DOUBLE_EQ(at_100k.std, std::sqrt(80000.0 / 3.0));  // divides by n, not n - 1

  // Between evaluations each seed contributes its last one at or before the step: 100, 200, 600.
  const SeedStatistic at_75k = statistic_at(group, 75000);
  EXPECT_EQ(at_75k.count, 3);
  EXPECT_DOUBLE_EQ(at_75k.mean, 300.0);
  EXPECT_DOUBLE_EQ(at_75k.std, std::sqrt(140000.0 / 3.0));

  const SeedStatistic at_0 = statistic_at(group, 0);
  EXPECT_DOUBLE_EQ(at_0.mean, 20.0);
  EXPECT_DOUBLE_EQ(at_0.std, std::sqrt(200.0 / 3.0));

  const SeedStatistic final = final_statistic(group);
  EXPECT_EQ(final.count, 3);
  EXPECT_DOUBLE_EQ(final.mean, 500.0);
}

TEST(RunResults, SeedsThatHaveNotReachedAStepAreLeftOutAndCounted) {
  const fs::path dir = fresh_dir("unfinished");
  write_fake_run(dir / "seed1", seed_run(1, {{0, 10}, {50000, 100}, {100000, 300}}));
  write_fake_run(dir / "seed2", seed_run(2, {{0, 20}, {50000, 200}, {100000, 500}}));
  write_fake_run(dir / "seed3", seed_run(3, {{0, 30}, {50000, 600}}));  // still training
  const CurveGroup group = group_runs(load_runs({dir}))[0];

  const SeedStatistic at_100k = statistic_at(group, 100000);
  EXPECT_EQ(at_100k.count, 2);
  EXPECT_EQ(at_100k.total, 3);
  EXPECT_DOUBLE_EQ(at_100k.mean, 400.0);
  EXPECT_DOUBLE_EQ(at_100k.std, 100.0);
  // Seed 3 has not trained to 75k either, although it has an evaluation before it.
  const SeedStatistic at_75k = statistic_at(group, 75000);
  EXPECT_EQ(at_75k.count, 2);
  EXPECT_DOUBLE_EQ(at_75k.mean, 150.0);
  EXPECT_DOUBLE_EQ(at_75k.std, 50.0);
  EXPECT_EQ(statistic_at(group, 50000).count, 3);
  EXPECT_EQ(statistic_at(group, 200000).count, 0);
  // final: every run's last evaluation, wherever it stopped.
  const SeedStatistic final = final_statistic(group);
  EXPECT_EQ(final.count, 3);
  EXPECT_DOUBLE_EQ(final.mean, (300.0 + 500.0 + 600.0) / 3.0);

  const std::vector<CurveStatistic> curve = mean_curve(group, 100000);
  ASSERT_EQ(curve.size(), 3u);
  EXPECT_EQ(curve[2].env_step, 100000);
  EXPECT_EQ(curve[2].statistic.count, 2);
  EXPECT_EQ(mean_curve(group, 60000).size(), 2u);
}

TEST(RunResults, AFinishedRunCoversItsBudgetBeyondItsLastEvaluation) {
  const fs::path dir = fresh_dir("finished");
  FakeRun finished = seed_run(1, {{0, 5}, {90000, 400}});
  finished.finished_env_steps = 100000;
  write_fake_run(dir / "a", finished);
  const CurveGroup group = group_runs(load_runs({dir}))[0];
  const SeedStatistic at_100k = statistic_at(group, 100000);
  EXPECT_EQ(at_100k.count, 1);
  EXPECT_DOUBLE_EQ(at_100k.mean, 400.0);
  EXPECT_DOUBLE_EQ(at_100k.std, 0.0);
  EXPECT_EQ(statistic_at(group, 100001).count, 0);
}

TEST(RunResults, FindsRunsRecursivelyOnceEachAndRefusesPathsWithoutRuns) {
  const fs::path dir = fresh_dir("find");
  write_fake_run(dir / "sweep" / "a", seed_run(1, {{0, 1}}));
  write_fake_run(dir / "sweep" / "deeper" / "b", seed_run(2, {{0, 1}}));
  fs::create_directories(dir / "sweep" / "a" / "checkpoints");
  fs::create_directories(dir / "empty");
  const auto found = find_run_directories({dir / "sweep", dir / "sweep" / "a"});  // a is named twice
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0].filename(), "a");
  EXPECT_EQ(found[1].filename(), "b");

  const std::string none = message_of([&] { find_run_directories({dir / "empty"}); });
  EXPECT_NE(none.find((dir / "empty").string()), std::string::npos) << none;
  EXPECT_NE(none.find("no run directory"), std::string::npos) << none;
  const std::string missing = message_of([&] { find_run_directories({dir / "nope"}); });
  EXPECT_NE(missing.find("no such file"), std::string::npos) << missing;
}

TEST(RunResults, GroupsBySeedSetsAndLabelsWhatTellsThemApart) {
  const fs::path dir = fresh_dir("group");
  FakeRun run = seed_run(1, {{0, 1}});
  write_fake_run(dir / "sac_1", run);
  run.seed = 2;
  write_fake_run(dir / "sac_2", run);
  run.method = "sac_idm";
  run.variant = "K=10";
  write_fake_run(dir / "idm_k10", run);
  run.variant = "K=2";
  write_fake_run(dir / "idm_k2", run);
  run.task = "cheetah-run";  // sorts before cartpole-swingup in the suite's order
  run.variant.clear();
  run.method = "sac";
  write_fake_run(dir / "cheetah", run);
  const std::vector<CurveGroup> groups = group_runs(load_runs({dir}));
  ASSERT_EQ(groups.size(), 4u);
  EXPECT_EQ(groups[0].task, "cheetah-run");
  EXPECT_EQ(groups[1].label, "sac");
  EXPECT_EQ(groups[1].seeds.size(), 2u);
  EXPECT_EQ(groups[2].label, "sac_idm (K=2)");  // K=2 before K=10
  EXPECT_EQ(groups[3].label, "sac_idm (K=10)");

  // Mixed observation kinds and action repeats without a variant show in the label.
  const fs::path mixed = fresh_dir("group_mixed");
  FakeRun pixels = seed_run(1, {{0, 1}});
  write_fake_run(mixed / "p", pixels);
  FakeRun states = pixels;
  states.obs = "states";
  write_fake_run(mixed / "s", states);
  FakeRun repeat4 = pixels;
  repeat4.action_repeat = 4;
  write_fake_run(mixed / "p4", repeat4);
  const std::vector<CurveGroup> labelled = group_runs(load_runs({mixed}));
  std::vector<std::string> labels;
  for (const CurveGroup& group : labelled) labels.push_back(group.label);
  EXPECT_EQ(labels, (std::vector<std::string>{"sac [pixels] K=4", "sac [pixels] K=8", "sac [states]"}));
}

TEST(RunResults, MalformedFilesNameTheFileLineAndValue) {
  const fs::path dir = fresh_dir("malformed");
  write_fake_run(dir, seed_run(1, {{0, 1}, {10000, 2}}));
  std::ofstream(dir / "eval.csv") << "env_step,episode_return_mean\n0,1.0\n10000,abc\n20000,3.0\n";
  const std::string bad_number = message_of([&] { load_run(dir); });
  EXPECT_NE(bad_number.find("eval.csv:3"), std::string::npos) << bad_number;
  EXPECT_NE(bad_number.find("abc"), std::string::npos) << bad_number;

  std::ofstream(dir / "eval.csv") << "step,return\n0,1.0\n";
  const std::string bad_header = message_of([&] { load_run(dir); });
  EXPECT_NE(bad_header.find("env_step"), std::string::npos) << bad_header;

  std::ofstream(dir / "eval.csv") << "env_step,episode_return_mean\n0,1.0,7\n";
  const std::string bad_fields = message_of([&] { load_run(dir); });
  EXPECT_NE(bad_fields.find("eval.csv:2"), std::string::npos) << bad_fields;

  std::ofstream(dir / "eval.csv") << "env_step,episode_return_mean\n0,1.0\n";
  std::ofstream(dir / "config.toml") << "[run]\ntask = \"cartpole-swingup\"\nmethod = \"sac\"\nobs = \"pixels\"\n";
  const std::string missing_key = message_of([&] { load_run(dir); });
  EXPECT_NE(missing_key.find("config.toml"), std::string::npos) << missing_key;
  EXPECT_NE(missing_key.find("run.seed"), std::string::npos) << missing_key;
}

TEST(RunResults, ReadsASummaryWithAndWithoutItsNewerFields) {
  const fs::path dir = fresh_dir("summary");
  EXPECT_FALSE(read_run_summary(dir / "summary.json").has_value());
  std::ofstream(dir / "summary.json")
      << R"({"final_eval_return": 251.7, "env_steps": 100000, "wall_s": 12204.5, "threads": 2, "machine": "AMD EPYC, 2 hardware threads"})";
  const auto full = read_run_summary(dir / "summary.json");
  ASSERT_TRUE(full.has_value());
  EXPECT_EQ(full->env_steps, 100000);
  EXPECT_EQ(full->final_eval_return, 251.7);
  EXPECT_DOUBLE_EQ(full->wall_s, 12204.5);
  EXPECT_EQ(full->threads, 2);
  EXPECT_EQ(full->machine, "AMD EPYC, 2 hardware threads");
  // Runs finished before threads and machine were recorded.
  std::ofstream(dir / "summary.json") << R"({"env_steps": 50000, "wall_s": 10.0})";
  const auto old = read_run_summary(dir / "summary.json");
  ASSERT_TRUE(old.has_value());
  EXPECT_EQ(old->threads, 0);
  EXPECT_EQ(old->machine, "");
  EXPECT_FALSE(old->final_eval_return.has_value());
  std::ofstream(dir / "summary.json") << R"({"env_steps": 50000, "threads": "two"})";
  const std::string wrong_type = message_of([&] { read_run_summary(dir / "summary.json"); });
  EXPECT_NE(wrong_type.find("summary.json: threads = \"two\" is not an integer"), std::string::npos) << wrong_type;
  std::ofstream(dir / "summary.json") << "[1, 2]";
  const std::string not_object = message_of([&] { read_run_summary(dir / "summary.json"); });
  EXPECT_NE(not_object.find("expected a JSON object"), std::string::npos) << not_object;
}

TEST(RunResults, AHalfWrittenLastLineOfARunningTrainingIsSkipped) {
  const fs::path dir = fresh_dir("half_written");
  write_fake_run(dir, seed_run(1, {{0, 1}}));
  std::ofstream(dir / "eval.csv") << "env_step,episode_return_mean,wall_s\n0,1.0,0.5\n10000,2.0,1.5\n20000,3.";
  const RunResult run = load_run(dir);
  ASSERT_EQ(run.evaluations.size(), 2u);
  EXPECT_EQ(run.evaluations.back().env_step, 10000);
}

TEST(ReferenceCurves, NormalisesPeerTaskNamesToOurs) {
  EXPECT_EQ(normalize_task_name("cartpole_swingup"), "cartpole-swingup");
  EXPECT_EQ(normalize_task_name("ball_in_cup_catch"), "ball_in_cup-catch");
  EXPECT_EQ(normalize_task_name("cup_catch"), "ball_in_cup-catch");
  EXPECT_EQ(normalize_task_name("reach_duplo"), "reach-duplo");
  EXPECT_EQ(normalize_task_name("cheetah_run"), "cheetah-run");
  EXPECT_EQ(normalize_task_name("reacher_easy"), "reacher-easy");
  EXPECT_EQ(normalize_task_name("hopper_hop"), "hopper-hop");
  EXPECT_EQ(normalize_task_name("walker_walk"), "walker-walk");
  EXPECT_EQ(normalize_task_name("finger_spin"), "finger-spin");
  EXPECT_EQ(normalize_task_name("cartpole_balance_sparse"), "cartpole-balance_sparse");
  EXPECT_EQ(normalize_task_name("point_mass_easy"), "point_mass-easy");
  EXPECT_EQ(normalize_task_name("cartpole-swingup"), "cartpole-swingup");  // already ours
}

TEST(ReferenceCurves, ReadsTheDrqLayout) {
  const fs::path dir = fresh_dir("reference_drq");
  std::ofstream(dir / "bench.csv") << "step,episode,episode_reward,env,seed,agent\n"
                                      "0,0,1.0,ball_in_cup_catch,1,DrQ\n"
                                      "10000,10,100.0,ball_in_cup_catch,1,DrQ\n"
                                      "20000,20,300.0,ball_in_cup_catch,1,DrQ\n"
                                      "0,0,3.0,ball_in_cup_catch,2,DrQ\n"
                                      "10000,10,200.0,ball_in_cup_catch,2,DrQ\n"
                                      "0,0,9.0,cartpole_swingup,1,DrQ\n";
  const std::vector<CurveGroup> groups = load_reference_curves(dir / "bench.csv");
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].task, "cartpole-swingup");  // the suite's order
  EXPECT_EQ(groups[1].task, "ball_in_cup-catch");
  const CurveGroup& cup = groups[1];
  EXPECT_TRUE(cup.reference);
  EXPECT_EQ(cup.method, "DrQ");
  EXPECT_EQ(cup.label, "DrQ");
  EXPECT_EQ(cup.obs, "pixels");
  ASSERT_EQ(cup.seeds.size(), 2u);
  EXPECT_EQ(cup.seeds[0].points.size(), 3u);
  const SeedStatistic at_10k = statistic_at(cup, 10000);
  EXPECT_EQ(at_10k.count, 2);
  EXPECT_DOUBLE_EQ(at_10k.mean, 150.0);
  EXPECT_DOUBLE_EQ(at_10k.std, 50.0);
  // A finished peer seed covers one evaluation interval past its last evaluation.
  EXPECT_EQ(statistic_at(cup, 20000).count, 2);
  EXPECT_DOUBLE_EQ(statistic_at(cup, 20000).mean, 250.0);
  EXPECT_EQ(statistic_at(cup, 30000).count, 1);
}

TEST(ReferenceCurves, ReadsTheDrqV2Layout) {
  const fs::path dir = fresh_dir("reference_drqv2");
  std::ofstream(dir / "drqv2_cup_catch.csv") << ",agent,task,seed,frame,episode_reward,hour\n"
                                                "0,DrQ-v2,cup_catch,1,0,0.0,0.0\n"
                                                "1,DrQ-v2,cup_catch,1,20000,80.0,0.05\n"
                                                "2,DrQ-v2,cup_catch,1,40000,400.0,0.1\n"
                                                "3,DrQ-v2,cup_catch,2,0,0.0,0.0\n"
                                                "4,DrQ-v2,cup_catch,2,20000,120.0,0.05\n"
                                                "5,DrQ-v2,cup_catch,2,40000,600.0,0.1\n";
  const std::vector<CurveGroup> groups = load_reference_curves(dir / "drqv2_cup_catch.csv");
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups[0].task, "ball_in_cup-catch");
  EXPECT_EQ(groups[0].label, "DrQ-v2");
  EXPECT_DOUBLE_EQ(statistic_at(groups[0], 30000).mean, 100.0);
  EXPECT_DOUBLE_EQ(statistic_at(groups[0], 30000).std, 20.0);
  // The budget is one interval past the last evaluation (DrQ-v2's 1M budget ends at 980k).
  EXPECT_DOUBLE_EQ(statistic_at(groups[0], 60000).mean, 500.0);
  EXPECT_EQ(statistic_at(groups[0], 60001).count, 0);

  std::ofstream(dir / "other.csv") << "a,b\n1,2\n";
  const std::string bad = message_of([&] { load_reference_curves(dir / "other.csv"); });
  EXPECT_NE(bad.find("other.csv"), std::string::npos) << bad;
  EXPECT_NE(bad.find("frame,episode_reward,task,seed,agent"), std::string::npos) << bad;
}

TEST(ReferenceCurves, TheSameAgentFromTwoFilesIsLabelledByFile) {
  const fs::path dir = fresh_dir("reference_two");
  const std::string rows = "step,episode,episode_reward,env,seed,agent\n0,0,1.0,cheetah_run,1,DrQ\n";
  std::ofstream(dir / "planet.csv") << rows;
  std::ofstream(dir / "dreamer.csv") << rows;
  const std::vector<CurveGroup> groups = load_reference_files({dir / "planet.csv", dir / "dreamer.csv"});
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].label, "DrQ (dreamer)");
  EXPECT_EQ(groups[1].label, "DrQ (planet)");
}

// The DrQ-v2 curves the repository ships give back the numbers docs/reproducing.md quotes from
// DrQ-v2's published files ("Where the peers' numbers come from"), by the same rule.
TEST(ReferenceCurves, TheShippedDrqV2CurvesGiveTheQuotedNumbers) {
  const std::vector<std::filesystem::path> files = default_reference_curves();
  ASSERT_EQ(files.size(), 1u);
  ASSERT_TRUE(fs::exists(files[0])) << files[0];
  const std::vector<CurveGroup> groups = load_reference_curves(files[0]);
  EXPECT_EQ(groups.size(), 8u);  // the eight tasks
  const CurveGroup* cartpole = nullptr;
  for (const CurveGroup& group : groups) {
    if (group.task == "cartpole-swingup") cartpole = &group;
  }
  ASSERT_NE(cartpole, nullptr);
  EXPECT_EQ(cartpole->method, "DrQ-v2");
  const struct {
    std::int64_t step;
    double mean, std;
  } expected[] = {{100000, 626, 254}, {500000, 846, 17}, {1000000, 865, 15}};
  for (const auto& e : expected) {
    const SeedStatistic s = statistic_at(*cartpole, e.step);
    EXPECT_EQ(s.count, 10) << e.step;
    EXPECT_NEAR(s.mean, e.mean, 0.5) << e.step;
    EXPECT_NEAR(s.std, e.std, 0.5) << e.step;
  }
}

}  // namespace
}  // namespace skipframe
