// `skipframe eval --run DIR`, run as a user runs it, on a short state run: by default it replays
// the run's own last evaluation; other seeds and episode counts are deterministic; a video of
// the first episode on request; bad input refused naming it, and the run directory untouched.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "program_runner.h"

namespace skipframe {
namespace {

namespace fs = std::filesystem;
using testing::fresh_temp_dir;
using testing::run_skipframe;

// A short state run of cartpole-swingup with small networks, evaluated with 2 episodes at its end.
std::string train_short_run(const std::string& name) {
  const std::string dir = fresh_temp_dir("eval_" + name) + "/run";
  const auto result = run_skipframe("train --task cartpole-swingup --method sac --obs states --seed 3 --env-steps 800"
                                    " --out " + dir +
                                    " --set run.eval_every=800 --set run.eval_episodes=2 --set train.seed_agent_steps=16"
                                    " --set train.batch_size=8 --set agent.hidden_dim=32");
  EXPECT_EQ(result.exit_status, 0) << result.err;
  return dir;
}

// eval.csv's last row: env_step and episode_return_mean.
std::pair<long, double> last_evaluation(const fs::path& eval_csv) {
  std::ifstream in(eval_csv);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  std::stringstream row(last);
  std::string step, mean;
  std::getline(row, step, ',');
  std::getline(row, mean, ',');
  return {std::stol(step), std::stod(mean)};
}

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    names.insert(entry.path().string() + " " + std::to_string(entry.is_regular_file() ? entry.file_size() : 0));
  }
  return names;
}

TEST(EvalCommand, ReplaysTheRunsLastEvaluationAndIsDeterministicElsewhere) {
  const std::string dir = train_short_run("replay");
  const std::set<std::string> before = listing(dir);
  const auto [step, mean] = last_evaluation(fs::path(dir) / "eval.csv");
  ASSERT_EQ(step, 800);

  const auto result = run_skipframe("eval --run " + dir + " --json");
  ASSERT_EQ(result.exit_status, 0) << result.err;
  const auto report = nlohmann::json::parse(result.out);
  EXPECT_EQ(report["method"], "sac");
  EXPECT_EQ(report["env_steps"], 800);
  EXPECT_EQ(report["episodes"], 2);
  EXPECT_EQ(report["returns"].size(), 2u);
  EXPECT_NEAR(report["return_mean"].get<double>(), mean, 1e-6 * (1.0 + std::abs(mean)))
      << "the final checkpoint's agent, the run's eval seed and episodes: eval.csv's last row";

  const std::string other = "eval --run " + dir + " --json --seed 7 --episodes 3";
  const auto first = run_skipframe(other), second = run_skipframe(other);
  ASSERT_EQ(first.exit_status, 0) << first.err;
  const auto a = nlohmann::json::parse(first.out), b = nlohmann::json::parse(second.out);
  EXPECT_EQ(a["env_seed"], 7);
  EXPECT_EQ(a["episodes"], 3);
  EXPECT_EQ(a["returns"].size(), 3u);
  EXPECT_EQ(a["returns"], b["returns"]) << "deterministic actions from fixed env seeds";

  const auto text = run_skipframe("eval --run " + dir + " --episodes 1");
  ASSERT_EQ(text.exit_status, 0) << text.err;
  EXPECT_NE(text.out.find("cartpole-swingup sac states seed 3, checkpoint at env step 800: 1 episode(s)"),
            std::string::npos)
      << text.out;
  EXPECT_EQ(listing(dir), before) << "eval writes nothing into the run";
}

TEST(EvalCommand, WritesAVideoOfTheFirstEpisode) {
  if (std::system("ffmpeg -hide_banner -version >/dev/null 2>&1") != 0) GTEST_SKIP() << "ffmpeg is not installed";
  const std::string dir = train_short_run("video");
  const fs::path video = fs::path(fresh_temp_dir("eval_video_out")) / "first.mp4";
  const auto result = run_skipframe("eval --run " + dir + " --episodes 1 --video " + video.string());
  ASSERT_EQ(result.exit_status, 0) << result.err;
  ASSERT_TRUE(fs::exists(video));
  EXPECT_GT(fs::file_size(video), 1000u);
  // cartpole: 1000 env steps an episode at K = 8: the reset frame and 125 decisions.
  EXPECT_NE(result.out.find("video of the first episode: " + video.string() + " (126 frames)"), std::string::npos)
      << result.out;
}

TEST(EvalCommand, BadInputIsRefusedNamingIt) {
  const auto missing = run_skipframe("eval --run /nonexistent/run");
  EXPECT_EQ(missing.exit_status, 2);
  EXPECT_NE(missing.err.find("/nonexistent/run"), std::string::npos) << missing.err;
  const std::string empty = fresh_temp_dir("eval_empty");
  const auto no_checkpoint = run_skipframe("eval --run " + empty);
  EXPECT_EQ(no_checkpoint.exit_status, 2);
  EXPECT_NE(no_checkpoint.err.find("no checkpoint"), std::string::npos) << no_checkpoint.err;

  const std::string dir = train_short_run("bad");
  const std::set<std::string> before = listing(dir);
  const auto zero = run_skipframe("eval --run " + dir + " --episodes 0");
  EXPECT_EQ(zero.exit_status, 2);
  EXPECT_NE(zero.err.find("--episodes 0 is out of range"), std::string::npos) << zero.err;
  const auto negative_seed = run_skipframe("eval --run " + dir + " --seed -1");
  EXPECT_EQ(negative_seed.exit_status, 2);
  EXPECT_NE(negative_seed.err.find("--seed -1 is out of range"), std::string::npos) << negative_seed.err;
  const auto no_folder = run_skipframe("eval --run " + dir + " --video /nonexistent/folder/a.mp4");
  EXPECT_EQ(no_folder.exit_status, 2);
  EXPECT_NE(no_folder.err.find("the folder /nonexistent/folder does not exist"), std::string::npos) << no_folder.err;
  const auto not_mp4 = run_skipframe("eval --run " + dir + " --video " + empty + "/a.avi");
  EXPECT_EQ(not_mp4.exit_status, 2);
  EXPECT_NE(not_mp4.err.find("must end in .mp4"), std::string::npos) << not_mp4.err;
  EXPECT_EQ(listing(dir), before);
}

}  // namespace
}  // namespace skipframe
