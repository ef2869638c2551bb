// `skipframe probe --run DIR`, run as a user runs it, on short state runs: the JSON table, the
// IDM candidate only where the agent has one, and a clear refusal for runs it cannot probe.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "program_runner.h"

namespace skipframe {
namespace {

using testing::fresh_temp_dir;
using testing::run_skipframe;

// A short state run of cartpole-swingup with small networks; its final checkpoint is probed.
std::string train_short_run(const std::string& name, const std::string& method, const std::string& extra = "") {
  const std::string dir = fresh_temp_dir("probe_" + name) + "/run";
  const auto result = run_skipframe("train --task cartpole-swingup --method " + method +
                                    " --obs states --seed 2 --env-steps 600 --out " + dir +
                                    " --set run.eval_every=600 --set run.eval_episodes=1 --set train.seed_agent_steps=16"
                                    " --set train.batch_size=8 --set agent.hidden_dim=32 --set agent.idm_hidden_dim=32 " +
                                    extra);
  EXPECT_EQ(result.exit_status, 0) << result.err;
  return dir;
}

TEST(ProbeCommand, SacIdmRunGivesEveryCandidate) {
  const std::string dir = train_short_run("sac_idm", "sac_idm");
  const auto result = run_skipframe("probe --run " + dir + " --samples 64 --json");
  ASSERT_EQ(result.exit_status, 0) << result.err;
  const auto report = nlohmann::json::parse(result.out);
  EXPECT_EQ(report["samples"], 64);
  EXPECT_EQ(report["method"], "sac_idm");
  EXPECT_EQ(report["env_steps"], 600);
  const auto& candidates = report["candidates"];
  for (const char* name : {"recorded", "idm", "average", "best", "hold", "random"}) {
    ASSERT_TRUE(candidates.contains(name)) << name;
    ASSERT_TRUE(candidates[name].is_object()) << name;
    EXPECT_TRUE(candidates[name]["pixel_error"].is_null()) << name;  // a state run renders nothing
  }
  EXPECT_LT(candidates["recorded"]["state_error"].get<double>(), 1e-5);
  EXPECT_GT(candidates["idm"]["state_error"].get<double>(), 0.0);
  // The searched constant starts from the average and keeps only improvements.
  EXPECT_LE(candidates["best"]["state_error"].get<double>(), candidates["average"]["state_error"].get<double>());
  EXPECT_GT(candidates["random"]["state_error"].get<double>(), candidates["recorded"]["state_error"].get<double>());

  // report --probe: the trainer's probe at its final evaluation (env step 600), one seed; a step
  // the run has not reached has no value.
  const auto probes = run_skipframe("report " + dir + " --probe --at 600,700");
  ASSERT_EQ(probes.exit_status, 0) << probes.err;
  std::istringstream lines(probes.out);
  std::string line, at_600, at_700;
  while (std::getline(lines, line)) {
    if (line.find("sac_idm") == std::string::npos) continue;
    if (line.find(" 600 ") != std::string::npos) at_600 = line;
    if (line.find(" 700 ") != std::string::npos) at_700 = line;
  }
  ASSERT_FALSE(at_600.empty()) << probes.out;
  ASSERT_FALSE(at_700.empty()) << probes.out;
  EXPECT_EQ(std::count(at_600.begin(), at_600.end(), '('), 6) << at_600;  // every candidate, "(1)" seed
  EXPECT_EQ(at_700.find('('), std::string::npos) << at_700;

  // plot --probe: the trend as a figure; a state run has no pixel errors to draw.
  const std::string png = fresh_temp_dir("probe_plot") + "/probe.png";
  const auto plotted = run_skipframe("plot " + dir + " --probe state_error --out " + png);
  ASSERT_EQ(plotted.exit_status, 0) << plotted.err;
  EXPECT_TRUE(std::filesystem::exists(png));
  const auto no_pixels = run_skipframe("plot " + dir + " --probe pixel_error --out " + png);
  EXPECT_EQ(no_pixels.exit_status, 2);
  EXPECT_NE(no_pixels.err.find("pixel_error"), std::string::npos) << no_pixels.err;

  // The plain table names every candidate.
  const auto table = run_skipframe("probe --run " + dir + " --samples 16");
  ASSERT_EQ(table.exit_status, 0) << table.err;
  for (const char* name : {"recorded", "idm", "average", "best", "hold", "random"}) {
    EXPECT_NE(table.out.find(name), std::string::npos) << name;
  }
}

TEST(ProbeCommand, SacRunNeedsItsSkippedFramesStored) {
  const std::string plain = train_short_run("sac", "sac");
  const auto refused = run_skipframe("probe --run " + plain + " --json");
  EXPECT_EQ(refused.exit_status, 2);
  EXPECT_NE(refused.err.find("buffer.skipped_frames = store"), std::string::npos) << refused.err;

  const std::string stored = train_short_run("sac_stored", "sac", "--set buffer.skipped_frames=store");
  const auto result = run_skipframe("probe --run " + stored + " --samples 32 --json");
  ASSERT_EQ(result.exit_status, 0) << result.err;
  const auto report = nlohmann::json::parse(result.out);
  EXPECT_TRUE(report["candidates"]["idm"].is_null());  // plain SAC carries no IDM
  EXPECT_TRUE(report["candidates"]["average"].is_object());
}

TEST(ProbeCommand, BadInputIsRefusedNamingIt) {
  const auto missing = run_skipframe("probe --run /nonexistent/run");
  EXPECT_EQ(missing.exit_status, 2);
  EXPECT_NE(missing.err.find("/nonexistent/run"), std::string::npos);
  const std::string empty = fresh_temp_dir("probe_empty");
  const auto no_checkpoint = run_skipframe("probe --run " + empty);
  EXPECT_EQ(no_checkpoint.exit_status, 2);
  EXPECT_NE(no_checkpoint.err.find("no checkpoint"), std::string::npos) << no_checkpoint.err;
  const std::string dir = train_short_run("bad_samples", "sac_avg");
  const auto bad = run_skipframe("probe --run " + dir + " --samples 0");
  EXPECT_EQ(bad.exit_status, 2);
  EXPECT_NE(bad.err.find("--samples"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace skipframe
