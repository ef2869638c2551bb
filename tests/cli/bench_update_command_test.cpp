// `skipframe bench update`, run as a user runs it, at tiny sizes: the report's keys and their
// consistency (the phases add up to the agent step), and its errors.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "program_runner.h"

namespace skipframe {
namespace {

using testing::run_skipframe;

const char* kTinyPixels =
    "--set env.render_size=40 --set agent.image_size=36 --set agent.hidden_dim=32 --set agent.conv_filters=8 "
    "--set agent.feature_dim=16 --set agent.idm_hidden_dim=16";

void expect_consistent_breakdown(const nlohmann::json& report) {
  const double step = report["ms_per_agent_step"].get<double>();
  EXPECT_GT(step, 0.0);
  double sum = 0.0;
  for (const char* phase : {"critic", "actor", "idm_fit", "relabel", "extra_critic", "sample", "other"}) {
    ASSERT_TRUE(report["breakdown_ms"].contains(phase)) << phase;
    EXPECT_GE(report["breakdown_ms"][phase].get<double>(), 0.0) << phase;
    sum += report["breakdown_ms"][phase].get<double>();
  }
  // Exclusive phases plus "other" make up the step (up to the timer's own cost).
  EXPECT_NEAR(sum, step, 0.02 * step + 0.05);
  EXPECT_GT(report["breakdown_ms"]["critic"].get<double>(), 0.0);
  EXPECT_GT(report["breakdown_ms"]["extra_critic"].get<double>(), 0.0);
  EXPECT_GT(report["breakdown_ms"]["sample"].get<double>(), 0.0);
  EXPECT_GT(report["act_ms"].get<double>(), 0.0);  // one action, timed alone
}

TEST(BenchUpdateCommand, PixelSacIdmReportsEveryPhaseAndBothRates) {
  const auto result = run_skipframe(std::string("bench update --task cartpole-swingup --method sac_idm --obs pixels "
                                                "--batch 8 --steps 2 --warmup 1 --episodes 1 --json ") + kTinyPixels);
  ASSERT_EQ(result.exit_status, 0) << result.err;
  const auto report = nlohmann::json::parse(result.out);
  EXPECT_EQ(report["method"], "sac_idm");
  EXPECT_EQ(report["batch"], 8);
  EXPECT_EQ(report["action_repeat"], 8);
  expect_consistent_breakdown(report);
  // The IDM step of the default (reference-order) update is its own phase, and D2 labels are inferred.
  EXPECT_GT(report["breakdown_ms"]["idm_fit"].get<double>(), 0.0);
  EXPECT_GT(report["breakdown_ms"]["relabel"].get<double>(), 0.0);
  EXPECT_EQ(report["idm_update"], "sequential");
  for (const char* key : {"critic_gflops", "conv_gflops", "conv_mix_gflops", "critic_update_gflop"}) {
    ASSERT_TRUE(report.contains(key)) << key;
    EXPECT_GT(report[key].get<double>(), 0.0) << key;
  }
}

TEST(BenchUpdateCommand, StateSacHasNoConvolutionCeiling) {
  const auto result = run_skipframe(
      "bench update --task cartpole-swingup --method sac --obs states --batch 16 --steps 5 --warmup 1 --episodes 1 "
      "--set agent.hidden_dim=32 --json");
  ASSERT_EQ(result.exit_status, 0) << result.err;
  const auto report = nlohmann::json::parse(result.out);
  expect_consistent_breakdown(report);
  EXPECT_EQ(report["breakdown_ms"]["idm_fit"].get<double>(), 0.0);  // plain SAC has no IDM
  EXPECT_EQ(report["breakdown_ms"]["relabel"].get<double>(), 0.0);
  EXPECT_TRUE(report["conv_gflops"].is_null());
  EXPECT_GT(report["critic_gflops"].get<double>(), 0.0);
}

TEST(BenchUpdateCommand, ProfileListsTheCriticUpdatesOperators) {
  const auto result = run_skipframe(std::string("bench update --task cartpole-swingup --method sac --obs pixels "
                                                "--batch 8 --steps 1 --warmup 1 --episodes 1 --profile 2 "
                                                "--profile-shapes --json ") + kTinyPixels);
  ASSERT_EQ(result.exit_status, 0) << result.err;
  const auto report = nlohmann::json::parse(result.out);
  EXPECT_EQ(report["torch_allocator"], "malloc");
  ASSERT_TRUE(report.contains("critic_update_operators"));
  const auto& rows = report["critic_update_operators"];
  ASSERT_FALSE(rows.empty());
  double previous = 1e300, share = 0.0;
  bool convolution = false, convolution_gradient = false;
  for (const auto& row : rows) {
    const double self_ms = row["self_ms_per_update"].get<double>();
    EXPECT_LE(self_ms, previous) << "rows are sorted by self time";
    previous = self_ms;
    share += row["share_of_update"].get<double>();
    const std::string name = row["operator"].get<std::string>();
    if (name == "aten::convolution_backward") {
      convolution_gradient = true;
      // One weight (and input) gradient per conv layer and update: the trunk has 4.
      EXPECT_DOUBLE_EQ(row["calls_per_update"].get<double>(), 1.0) << row["input_shapes"];
    }
    if (name.find("convolution") != std::string::npos && name != "aten::convolution_backward") convolution = true;
    // Every row records its inputs' sizes but the autograd engine's own ranges
    // ("autograd::engine::evaluate_function: AddBackward0"), which take none; whether those pass
    // the 0.05 ms cut depends on the machine's speed.
    if (name.rfind("autograd::engine::", 0) != 0) {
      EXPECT_FALSE(row["input_shapes"].get<std::string>().empty()) << name;
    }
  }
  EXPECT_TRUE(convolution);
  EXPECT_TRUE(convolution_gradient);
  // Self times are disjoint parts of the profiled update: together more than nothing and never more
  // than all of it. (How much of a tiny network's update happens inside operators depends on the load.)
  EXPECT_GT(share, 0.0);
  EXPECT_LE(share, 1.05);
}

TEST(BenchUpdateCommand, BadInputIsOneClearLine) {
  const auto unknown_method = run_skipframe("bench update --method sac_turbo --obs states --steps 1");
  EXPECT_EQ(unknown_method.exit_status, 2);
  EXPECT_NE(unknown_method.err.find("sac_turbo"), std::string::npos) << unknown_method.err;
  const auto bad_key = run_skipframe("bench update --obs states --steps 1 --set agent.hidden_dims=3");
  EXPECT_EQ(bad_key.exit_status, 2);
  EXPECT_NE(bad_key.err.find("hidden_dims"), std::string::npos) << bad_key.err;
  const auto bad_profile = run_skipframe("bench update --obs states --profile -3");
  EXPECT_EQ(bad_profile.exit_status, 2);
  EXPECT_NE(bad_profile.err.find("--profile"), std::string::npos) << bad_profile.err;
  const auto bad_batch = run_skipframe("bench update --obs states --batch 0");
  EXPECT_EQ(bad_batch.exit_status, 2);
  EXPECT_NE(bad_batch.err.find("--batch"), std::string::npos) << bad_batch.err;
}

}  // namespace
}  // namespace skipframe
