// Calibrating a sweep's estimates by its runs finished on this machine: which runs count, how the
// ratio is formed, and which runs it scales.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "experiments/sweep/cost_calibration.h"

namespace skipframe {
namespace {

namespace fs = std::filesystem;

const std::string kHere = "this machine";

struct SweepBuilder {
  fs::path root = fs::temp_directory_path() / ("skipframe_cost_calibration_" + std::to_string(::getpid()));
  std::vector<SweepRun> runs;

  SweepBuilder() {
    fs::remove_all(root);
    fs::create_directories(root);
  }
  ~SweepBuilder() { fs::remove_all(root); }

  // A run estimated at `estimated_s` (all of it training updates, so a scaled total is easy to check).
  SweepRun& add(const std::string& name, const std::string& obs, const std::string& method, double estimated_s,
                RunState state) {
    SweepRun run;
    run.plan.run.name = name;
    run.plan.prepared.settings.obs = obs;
    run.plan.prepared.settings.method = method;
    RunCost cost;
    cost.update_s = estimated_s;
    cost.memory_bytes = 2e9;
    run.plan.cost = cost;
    run.cost_to_go = cost;
    run.dir = root / name;
    run.state = state;
    fs::create_directories(run.dir);
    runs.push_back(run);
    return runs.back();
  }

  // `summary` is summary.json's text, read as plan_sweep reads it.
  void finish(const std::string& name, const std::string& obs, const std::string& method, double estimated_s,
              const std::string& summary) {
    SweepRun& run = add(name, obs, method, estimated_s, RunState::Finished);
    std::ofstream(run.dir / "summary.json") << summary;
    run.summary = readable_run_summary(run.dir);
  }
};

std::string summary_json(double wall_s, int threads, const std::string& machine) {
  return "{\"env_steps\": 100000, \"wall_s\": " + std::to_string(wall_s) + ", \"threads\": " + std::to_string(threads) +
         ", \"machine\": \"" + machine + "\"}";
}

TEST(CostCalibration, RatioIsWallTimesThreadsOverTheEstimateOfRunsFinishedHere) {
  SweepBuilder sweep;
  sweep.finish("a", "pixels", "sac", 1000, summary_json(2500, 1, kHere));
  sweep.finish("b", "pixels", "sac", 1000, summary_json(1750, 2, kHere));    // 3500 CPU s
  sweep.finish("elsewhere", "pixels", "sac", 1000, summary_json(9000, 1, "another machine"));
  sweep.finish("old", "pixels", "sac", 1000, R"({"env_steps": 100000, "wall_s": 9000})");  // no machine recorded
  sweep.finish("broken", "pixels", "sac", 1000, "{ not json");
  EXPECT_FALSE(sweep.runs.back().summary.has_value()) << "an unreadable summary is no measurement, not an error";
  const CostCalibration calibration = calibrate_costs(sweep.runs, kHere, 1);
  EXPECT_EQ(calibration.runs, 2);
  const CalibrationRatio* ratio = calibration.ratio_for("pixels", "sac");
  ASSERT_NE(ratio, nullptr);
  EXPECT_DOUBLE_EQ(ratio->ratio(), (2500.0 + 3500.0) / 2000.0);
  EXPECT_EQ(calibration.ratio_for("states", "sac"), nullptr);

  // The table measured at 2 threads: its estimates are wall time at 2 threads, twice the CPU time.
  EXPECT_DOUBLE_EQ(calibrate_costs(sweep.runs, kHere, 2).ratio_for("pixels", "sac")->ratio(), 6000.0 / 4000.0);
}

TEST(CostCalibration, AMethodsOwnRatioComesFirstThenItsObservationKinds) {
  SweepBuilder sweep;
  sweep.finish("sac", "pixels", "sac", 1000, summary_json(2000, 1, kHere));
  sweep.finish("idm", "pixels", "sac_idm", 1000, summary_json(4000, 1, kHere));
  sweep.finish("states", "states", "sac", 1000, summary_json(1500, 1, kHere));
  sweep.add("idm2", "pixels", "sac_idm", 1000, RunState::New);
  sweep.add("avg2", "pixels", "sac_avg", 1000, RunState::Interrupted).cost_to_go.update_s = 400;
  sweep.add("states2", "states", "sac_idm", 1000, RunState::New);
  const CostCalibration calibration = calibrate_costs(sweep.runs, kHere, 1);
  EXPECT_EQ(apply_calibration(sweep.runs, calibration), 3);
  const auto& runs = sweep.runs;
  EXPECT_DOUBLE_EQ(runs[3].cost_to_go.total_s(), 4000.0);  // sac_idm's own ratio, 4
  EXPECT_DOUBLE_EQ(runs[3].plan.cost->total_s(), 4000.0);
  EXPECT_DOUBLE_EQ(runs[4].cost_to_go.total_s(), 1200.0);  // no sac_avg finished: pixels' 6000/2000 = 3
  EXPECT_DOUBLE_EQ(runs[4].plan.cost->total_s(), 3000.0);
  EXPECT_DOUBLE_EQ(runs[5].cost_to_go.total_s(), 1500.0);  // states' 1.5
  EXPECT_DOUBLE_EQ(runs[5].cost_to_go.memory_bytes, 2e9);  // memory is not time
  EXPECT_DOUBLE_EQ(runs[0].cost_to_go.total_s(), 1000.0);  // finished runs are left as they were
  const std::string text = calibration_text(calibration);
  EXPECT_NE(text.find("pixels x 3.00 over 2 runs"), std::string::npos) << text;
  EXPECT_NE(text.find("states x 1.50 over 1 run"), std::string::npos) << text;
}

TEST(CostCalibration, WithoutARunFinishedHereNothingIsScaled) {
  SweepBuilder sweep;
  sweep.finish("elsewhere", "pixels", "sac", 1000, summary_json(2000, 1, "another machine"));
  sweep.add("next", "pixels", "sac", 1000, RunState::New);
  const CostCalibration calibration = calibrate_costs(sweep.runs, kHere, 1);
  EXPECT_EQ(apply_calibration(sweep.runs, calibration), 0);
  EXPECT_DOUBLE_EQ(sweep.runs[1].cost_to_go.total_s(), 1000.0);
  EXPECT_NE(calibration_text(calibration).find("no run of this preset in the output folder has finished on this machine"), std::string::npos);
}

}  // namespace
}  // namespace skipframe
