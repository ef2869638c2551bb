// `skipframe bench costs`, run as a user runs it, at tiny agent sizes and one task: the table it
// writes is one that load_cost_table reads and `sweep --costs` estimates with, it records the
// sizes it measured at and keeps the base table's replay bytes; bad input fails before measuring.
#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/util/config.h"
#include "experiments/sweep/cost_model.h"
#include "program_runner.h"

namespace skipframe {
namespace {

using testing::fresh_temp_dir;
using testing::run_skipframe;

const char* kTinyAgent =
    "--set env.render_size=40 --set agent.image_size=36 --set agent.hidden_dim=32 --set agent.conv_filters=8 "
    "--set agent.feature_dim=16 --set agent.idm_hidden_dim=16";

const char* kMethods[] = {"sac", "sac_avg", "sac_idm", "sac_idm_aux", "rad", "rad_avg", "rad_idm"};

TEST(BenchCostsCommand, WritesATableThatEstimatesRuns) {
  const std::string dir = fresh_temp_dir("bench_costs");
  const std::string table = dir + "/costs.toml";
  const auto result = run_skipframe("bench costs --tasks cartpole-swingup --frames 3 --batch 8 --steps 1 --warmup 0 "
                                    "--out " + table + " " + kTinyAgent);
  ASSERT_EQ(result.exit_status, 0) << result.err;
  EXPECT_NE(result.out.find("cartpole-swingup frames/s (default)"), std::string::npos) << result.out;

  const Config measured = Config::load_file(table);
  EXPECT_EQ(measured.get_int("measurement.batch"), 8);
  EXPECT_EQ(measured.get_int("measurement.image_size"), 36);
  EXPECT_EQ(measured.get_int("measurement.conv_filters"), 8);
  EXPECT_EQ(measured.get_int("measurement.hidden_dim"), 32);
  EXPECT_EQ(measured.get_int("measurement.threads"), 1);
  EXPECT_FALSE(measured.get_string("measurement.machine").empty());
  // Only the task asked for; its bytes per frame are the base table's, its rates this machine's.
  EXPECT_FALSE(measured.contains("task.cheetah-run.control_steps_per_s"));
  const Config base = Config::load_file(std::filesystem::path(SKIPFRAME_SOURCE_DIR) / "experiments" / "costs.toml");
  EXPECT_EQ(measured.get_double("task.cartpole-swingup.frame_bytes"), base.get_double("task.cartpole-swingup.frame_bytes"));
  EXPECT_GT(measured.get_double("task.cartpole-swingup.control_steps_per_s"), 0.0);
  // The fast setting (no shadows, no multisampling) renders more frames per second than the default.
  EXPECT_GT(measured.get_double("task.cartpole-swingup.render_frames_per_s.fast"),
            measured.get_double("task.cartpole-swingup.render_frames_per_s.default"));
  for (const char* obs : {"pixels", "states"}) {
    for (const char* method : kMethods) {
      EXPECT_GT(measured.get_double(std::string("update.") + obs + ".step_ms." + method), 0.0) << obs << " " << method;
    }
    for (const char* key : {"extra_ms", "idm_fit_ms", "act_ms"}) {
      EXPECT_GT(measured.get_double(std::string("update.") + obs + "." + key), 0.0) << obs << " " << key;
    }
  }

  // The size exponents (tests/experiments/cost_measurement_test.cpp tests the fit) are written,
  // and the table reads back with them.
  EXPECT_TRUE(measured.contains("update.pixels.batch_exponent"));
  EXPECT_TRUE(measured.contains("update.states.hidden_dim_exponent"));
  EXPECT_NO_THROW(load_cost_table(table));

  // A preset on that task is estimated from the new table.
  const auto sweep = run_skipframe("sweep --preset pixels-cartpole-b32 --out " + dir + "/runs --dry-run --costs " + table);
  ASSERT_EQ(sweep.exit_status, 0) << sweep.err;
  EXPECT_NE(sweep.out.find("est."), std::string::npos) << sweep.out;
}

// `bench costs --cache` writes the table that `presets` and `sweep` then estimate from, on this
// machine and with this binary, saying how old it is; `--costs shipped` still picks the project's.
TEST(BenchCostsCommand, TheCachedTableIsWhatPresetsAndSweepEstimateFrom) {
  const std::string dir = fresh_temp_dir("bench_costs_cache");
  const std::string environment = "-u SKIPFRAME_COST_TABLE XDG_CACHE_HOME=" + dir + "/cache";
  const auto measured = testing::run_skipframe_with(
      environment, "bench costs --cache --quick --frames 2 --steps 1 --warmup 0 " + std::string(kTinyAgent));
  ASSERT_EQ(measured.exit_status, 0) << measured.err;
  EXPECT_NE(measured.out.find(dir + "/cache/skipframe/costs/costs-"), std::string::npos) << measured.out;
  std::string cached;
  for (const auto& entry : std::filesystem::directory_iterator(dir + "/cache/skipframe/costs")) cached = entry.path().string();
  ASSERT_FALSE(cached.empty());
  const Config table = Config::load_file(cached);
  EXPECT_EQ(table.get_int("measurement.hidden_dim"), 32);
  EXPECT_NE(table.get_string_list("measurement.commands").at(0).find("bench costs --quick --frames 2"), std::string::npos);

  const auto presets = testing::run_skipframe_with(environment, "presets --json");
  ASSERT_EQ(presets.exit_status, 0) << presets.err;
  EXPECT_EQ(presets.err.find("measuring"), std::string::npos) << "nothing is measured again: " << presets.err;
  const nlohmann::json report = nlohmann::json::parse(presets.out);
  EXPECT_EQ(report.at("cost_table").get<std::string>(), cached);
  EXPECT_NE(report.at("cost_table_source").get<std::string>().find("by this binary"), std::string::npos);
  EXPECT_NE(report.at("cost_table_source").get<std::string>().find(" ago"), std::string::npos);

  const auto sweep = testing::run_skipframe_with(environment, "sweep --preset demo --dry-run --out " + dir + "/runs");
  ASSERT_EQ(sweep.exit_status, 0) << sweep.err;
  EXPECT_NE(sweep.out.find("(cost table: measured on this machine by this binary"), std::string::npos) << sweep.out;

  const auto shipped = testing::run_skipframe_with(environment, "presets --json --costs shipped");
  ASSERT_EQ(shipped.exit_status, 0) << shipped.err;
  EXPECT_NE(nlohmann::json::parse(shipped.out).at("cost_table").get<std::string>().find("experiments/costs.toml"),
            std::string::npos);
}

TEST(BenchCostsCommand, BadInputIsOneClearLineAndWritesNothing) {
  const std::string dir = fresh_temp_dir("bench_costs_bad");
  const std::string table = dir + "/costs.toml";
  const auto unknown_task = run_skipframe("bench costs --tasks cartpole-swingup,pong --out " + table);
  EXPECT_EQ(unknown_task.exit_status, 2);
  EXPECT_NE(unknown_task.err.find("'pong'"), std::string::npos) << unknown_task.err;
  EXPECT_NE(unknown_task.err.find("cheetah-run"), std::string::npos) << unknown_task.err;  // what is allowed
  const auto bad_batch = run_skipframe("bench costs --batch 0 --out " + table);
  EXPECT_EQ(bad_batch.exit_status, 2);
  EXPECT_NE(bad_batch.err.find("--batch"), std::string::npos) << bad_batch.err;
  const auto bad_steps = run_skipframe("bench costs --steps -1 --out " + table);
  EXPECT_EQ(bad_steps.exit_status, 2);
  EXPECT_NE(bad_steps.err.find("--steps"), std::string::npos) << bad_steps.err;
  const auto missing_base = run_skipframe("bench costs --base " + dir + "/none.toml --out " + table);
  EXPECT_EQ(missing_base.exit_status, 2);
  EXPECT_NE(missing_base.err.find("none.toml"), std::string::npos) << missing_base.err;
  EXPECT_FALSE(std::filesystem::exists(table));
}

}  // namespace
}  // namespace skipframe
