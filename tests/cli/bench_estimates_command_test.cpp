// `skipframe bench estimates`, as a user runs it on finished runs: each run's estimate, from the
// cost table `presets` would use, beside the wall time its summary.json records; runs not finished
// are named and skipped, and paths with no finished run are one line and exit 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "program_runner.h"

namespace skipframe {
namespace {

using testing::fresh_temp_dir;
using testing::run_skipframe;
using testing::slurp;
using testing::tiny_state_train;

TEST(BenchEstimatesCommand, SetsEachFinishedRunsWallTimeBesideItsEstimate) {
  const std::filesystem::path dir = fresh_temp_dir("bench_estimates");
  ASSERT_EQ(run_skipframe(tiny_state_train(dir / "finished", 400)).exit_status, 0);
  std::filesystem::create_directories(dir / "unfinished");
  for (const char* file : {"config.toml", "eval.csv"}) {
    std::filesystem::copy_file(dir / "finished" / file, dir / "unfinished" / file);
  }

  const auto result = run_skipframe("bench estimates " + dir.string() + " --json --out " + (dir / "e.json").string());
  ASSERT_EQ(result.exit_status, 0) << result.err;
  const nlohmann::json report = nlohmann::json::parse(result.out);
  EXPECT_EQ(nlohmann::json::parse(slurp(dir / "e.json")), report);
  EXPECT_NE(report.at("cost_table").get<std::string>().find("costs.toml"), std::string::npos);
  ASSERT_EQ(report.at("runs").size(), 1u);
  const nlohmann::json& run = report.at("runs").at(0);
  EXPECT_EQ(run.at("task"), "cartpole-swingup");
  EXPECT_EQ(run.at("method"), "sac_idm");
  EXPECT_EQ(run.at("env_steps"), 400);
  EXPECT_EQ(run.at("threads"), 1);
  EXPECT_TRUE(run.at("same_machine").get<bool>());
  const nlohmann::json summary = nlohmann::json::parse(slurp(dir / "finished" / "summary.json"));
  EXPECT_DOUBLE_EQ(run.at("measured_s").get<double>(), summary.at("wall_s").get<double>());
  EXPECT_GT(run.at("estimated_s").get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(run.at("measured_over_estimated").get<double>(),
                   run.at("measured_s").get<double>() / run.at("estimated_s").get<double>());
  ASSERT_EQ(report.at("skipped").size(), 1u);
  EXPECT_NE(report.at("skipped").at(0).get<std::string>().find("unfinished: not finished"), std::string::npos);

  // As a table, with the worst factor said.
  const auto table = run_skipframe("bench estimates " + (dir / "finished").string());
  ASSERT_EQ(table.exit_status, 0) << table.err;
  EXPECT_NE(table.out.find("measured / estimated"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("Worst run: off by"), std::string::npos) << table.out;

  const auto none = run_skipframe("bench estimates " + (dir / "unfinished").string());
  EXPECT_EQ(none.exit_status, 2);
  EXPECT_NE(none.err.find("has finished"), std::string::npos) << none.err;
  EXPECT_EQ(testing::lines_of(none.err).size(), 1u) << none.err;
}

}  // namespace
}  // namespace skipframe
