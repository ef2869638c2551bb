// The cost model's measured sizes: a table records the batch and network sizes its update costs
// were measured at, and a run's update cost scales from those, not from fixed ones.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/util/errors.h"
#include "experiments/sweep/cost_model.h"
#include "experiments/sweep/preset.h"
#include "experiments/sweep/run_plan.h"

namespace skipframe {
namespace {

const RunCost& cost_of(const std::vector<PlannedRun>& runs, const std::string& name) {
  for (const PlannedRun& run : runs) {
    if (run.run.name == name) return *run.cost;
  }
  throw std::runtime_error("no run " + name);
}

// The shipped table with `lines` added to its `section` ([measurement] by default), written to a fresh file.
std::filesystem::path shipped_table_with(const std::string& lines, const std::string& name,
                                         const std::string& section = "measurement") {
  std::ifstream in(default_cost_table_path());
  std::stringstream text;
  text << in.rdbuf();
  std::string table = text.str();
  const std::string header = "[" + section + "]\n";
  table.insert(table.find(header) + header.size(), lines);
  const std::filesystem::path file = std::filesystem::temp_directory_path() / ("skipframe_cost_model_" + name + ".toml");
  std::ofstream(file) << table;
  return file;
}

TEST(CostModel, UpdateCostsScaleFromTheBatchTheTableWasMeasuredAt) {
  const CostTable at_128 = load_cost_table(default_cost_table_path());
  EXPECT_EQ(at_128.sizes.batch, 128);  // the default when [measurement] does not say
  const CostTable at_32 = load_cost_table(shipped_table_with("batch = 32\n", "batch32"));
  EXPECT_EQ(at_32.sizes.batch, 32);

  // The same step costs measured at batch 32 instead of 128: a batch-32 run's updates cost what a
  // batch-128 run's cost under the shipped table, and its env steps are unchanged.
  const std::vector<PlannedRun> full = plan_runs(load_preset("pixels-cartpole").runs, &at_128);
  const std::vector<PlannedRun> small = plan_runs(load_preset("pixels-cartpole-b32").runs, &at_32);
  for (const char* name : {"cartpole-swingup__sac__s1", "cartpole-swingup__sac_idm__s1"}) {
    const RunCost& a = cost_of(full, name);
    const RunCost& b = cost_of(small, name);
    EXPECT_NEAR(b.update_s, a.update_s, 1e-9 * a.update_s) << name;
    EXPECT_NEAR(b.idm_pretrain_s, a.idm_pretrain_s, 1e-9 * a.idm_pretrain_s + 1e-12) << name;
    EXPECT_NEAR(b.train_env_s, a.train_env_s, 1e-9 * a.train_env_s) << name;
  }
  // And under one table, the batch-32 run's updates cost a quarter of the batch-128 run's.
  const std::vector<PlannedRun> small_128 = plan_runs(load_preset("pixels-cartpole-b32").runs, &at_128);
  EXPECT_NEAR(cost_of(small_128, "cartpole-swingup__sac__s1").update_s,
              cost_of(full, "cartpole-swingup__sac__s1").update_s / 4, 1e-6);
}

// A table's fitted exponents replace the arithmetic's: cost ~ batch^b from pixels, ~ hidden_dim^h
// from states (1 and 2 where the table has none, as the shipped one).
TEST(CostModel, FittedSizeExponentsScaleTheUpdates) {
  const CostTable shipped = load_cost_table(default_cost_table_path());
  EXPECT_EQ(shipped.pixels.batch_exponent, 1.0);
  EXPECT_EQ(shipped.states.hidden_dim_exponent, 2.0);
  const CostTable fitted_states =
      load_cost_table(shipped_table_with("hidden_dim_exponent = 1.0\n", "hidden_exponent", "update.states"));
  const CostTable fitted_pixels =
      load_cost_table(shipped_table_with("batch_exponent = 0.5\n", "batch_exponent", "update.pixels"));
  EXPECT_EQ(fitted_states.states.hidden_dim_exponent, 1.0);
  EXPECT_EQ(fitted_pixels.pixels.batch_exponent, 0.5);

  // The demo's state runs are at hidden_dim 256, a quarter of the measured 1024: (1/4)^1 against (1/4)^2.
  const std::vector<PresetRun> demo = load_preset("demo").runs;
  const std::vector<PlannedRun> under_shipped = plan_runs(demo, &shipped);
  const std::vector<PlannedRun> under_fitted = plan_runs(demo, &fitted_states);
  const RunCost& arithmetic = cost_of(under_shipped, "cartpole-swingup__sac__states__s1");
  const RunCost& fitted = cost_of(under_fitted, "cartpole-swingup__sac__states__s1");
  EXPECT_NEAR(fitted.update_s, 4 * arithmetic.update_s, 1e-9 * fitted.update_s);
  EXPECT_NEAR(fitted.train_env_s, arithmetic.train_env_s, 1e-9 * fitted.train_env_s);

  // Batch 32 against the measured 128 from pixels: (1/4)^0.5 = 1/2 of the batch-128 run's updates.
  const std::vector<PlannedRun> full = plan_runs(load_preset("pixels-cartpole").runs, &fitted_pixels);
  const std::vector<PlannedRun> small = plan_runs(load_preset("pixels-cartpole-b32").runs, &fitted_pixels);
  EXPECT_NEAR(cost_of(small, "cartpole-swingup__sac__s1").update_s, cost_of(full, "cartpole-swingup__sac__s1").update_s / 2,
              1e-6);
}

// A method the table has not measured is estimated from the nearest measured one and its agent's
// cost next to SAC's, never refused; so is a run whose [method] swapped a part of its method.
TEST(CostModel, AMethodWithNoMeasuredCostGetsAnEstimate) {
  const CostTable table = load_cost_table(default_cost_table_path());
  ASSERT_EQ(table.pixels.step_ms.count("drq"), 0u);  // drq from pixels: not measured
  Config config;
  config.set_string("run.task", "cartpole-swingup");
  config.set_string("run.obs", "pixels");
  config.set_int("run.seed", 1);
  config.set_int("run.env_steps", 100000);
  std::vector<PresetRun> runs;
  for (const char* method : {"drq", "sac"}) {
    config.set_string("run.method", method);
    runs.push_back(PresetRun{std::string("cartpole-swingup__") + method + "__s1", config});
  }
  config.set_string("run.method", "sac");
  config.set_string("method.agent", "drq");
  runs.push_back(PresetRun{"cartpole-swingup__sac_as_drq__s1", config});
  const std::vector<PlannedRun> planned = plan_runs(runs, &table);
  const RunCost& drq = cost_of(planned, "cartpole-swingup__drq__s1");
  const RunCost& sac = cost_of(planned, "cartpole-swingup__sac__s1");
  const RunCost& swapped = cost_of(planned, "cartpole-swingup__sac_as_drq__s1");
  EXPECT_EQ(sac.basis, "measured");
  EXPECT_NE(drq.basis.find("estimated"), std::string::npos) << drq.basis;
  EXPECT_GT(drq.update_s, sac.update_s);  // DrQ's critic steps take two draws each
  EXPECT_NE(swapped.basis.find("estimated"), std::string::npos) << swapped.basis;
  EXPECT_NEAR(swapped.update_s, drq.update_s, 1e-9 * drq.update_s);
}

TEST(CostModel, WhatIsLeftOfARunFollowsItsCheckpoint) {
  const CostTable table = load_cost_table(default_cost_table_path());
  const std::vector<PlannedRun> runs = plan_runs(load_preset("pixels-cartpole-b32").runs, &table);
  for (const PlannedRun& run : runs) {
    if (run.run.name != "cartpole-swingup__sac_idm__s1") continue;
    const RunCost& full = *run.cost;
    const TrainerSettings& s = run.prepared.settings;
    const std::int64_t seed_end = static_cast<std::int64_t>(s.seed_agent_steps) * s.action_repeat;
    ASSERT_GT(full.idm_pretrain_s, 0.0);
    EXPECT_DOUBLE_EQ(remaining_run_cost(full, s, 0).total_s(), full.total_s());
    EXPECT_DOUBLE_EQ(remaining_run_cost(full, s, s.env_steps).total_s(), 0.0);
    // Halfway through the seed phase: half of it, the pre-training and all the training are left.
    const RunCost seeding = remaining_run_cost(full, s, seed_end / 2);
    EXPECT_NEAR(seeding.seed_s, full.seed_s / 2, 1e-9 * full.seed_s);
    EXPECT_DOUBLE_EQ(seeding.idm_pretrain_s, full.idm_pretrain_s);
    EXPECT_DOUBLE_EQ(seeding.update_s, full.update_s);
    // Halfway through the training: no seed phase, no pre-training, half the updates.
    const RunCost training = remaining_run_cost(full, s, (seed_end + s.env_steps) / 2);
    EXPECT_EQ(training.seed_s, 0.0);
    EXPECT_EQ(training.idm_pretrain_s, 0.0);
    EXPECT_NEAR(training.update_s, full.update_s / 2, 1e-9 * full.update_s);
    EXPECT_NEAR(training.train_env_s, full.train_env_s / 2, 1e-9 * full.train_env_s);
    EXPECT_EQ(training.memory_bytes, full.memory_bytes);  // the store still fills up
    return;
  }
  FAIL() << "no run cartpole-swingup__sac_idm__s1 in pixels-cartpole-b32";
}

TEST(CostModel, AMeasuredSizeMustBePositive) {
  const std::filesystem::path file = shipped_table_with("hidden_dim = 0\n", "bad_size");
  try {
    load_cost_table(file);
    FAIL() << "a zero hidden_dim was accepted";
  } catch (const UsageError& error) {
    EXPECT_NE(std::string(error.what()).find("measurement.hidden_dim"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace skipframe
