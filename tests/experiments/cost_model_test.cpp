// The cost model's measured sizes: a table records the batch and network sizes its update costs
// were measured at, and a run's update cost scales from those, not from fixed ones.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/errors.h"
#include "experiments/cost_model.h"
#include "experiments/preset.h"
#include "experiments/run_plan.h"

namespace skipframe {
namespace {

const RunCost& cost_of(const std::vector<PlannedRun>& runs, const std::string& name) {
  for (const PlannedRun& run : runs) {
    if (run.run.name == name) return *run.cost;
  }
  throw std::runtime_error("no run " + name);
}

// The shipped table with `lines` added to its [measurement] section, written to a fresh file.
std::filesystem::path shipped_table_with(const std::string& lines, const std::string& name) {
  std::ifstream in(default_cost_table_path());
  std::stringstream text;
  text << in.rdbuf();
  std::string table = text.str();
  const std::string header = "[measurement]\n";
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
