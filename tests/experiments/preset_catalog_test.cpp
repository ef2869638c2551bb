// Every shipped preset loads, expands to the runs the paper's figure needs, and every one of its
// runs passes prepare_run (no invalid key or value) and has a cost estimate; plus the preset
// features the catalog relies on (overrides, variants narrowed by task).
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>

#include "core/util/errors.h"
#include "experiments/sweep/cost_model.h"
#include "experiments/sweep/preset.h"
#include "experiments/sweep/run_plan.h"

namespace skipframe {
namespace {

const PlannedRun& find_run(const std::vector<PlannedRun>& runs, const std::string& name) {
  for (const PlannedRun& run : runs) {
    if (run.run.name == name) return run;
  }
  throw std::runtime_error("no run " + name);
}

double agent_double(const PlannedRun& run, const std::string& key) { return run.prepared.config.get_double("agent." + key); }

TEST(PresetCatalog, EveryPresetExpandsToItsExpectedRunsAndEveryRunPrepares) {
  // tasks x methods x seeds (x variants): the paper's six tasks and 5 seeds unless noted.
  const std::map<std::string, std::size_t> expected = {
      {"base", 6 * 1 * 5},
      {"demo", 3},
      {"claims-states", 4 * 2 * 5},      // sac_oracle and sac_avg_aux on four tasks
      {"fig4", 6 * 3 * 5},
      {"fig5", 6 * 2 * 5},
      {"fig6", 6 * 3 * 5},
      {"fig7", 3 * 2 * 3 * 5},           // K = 2, 4, 8
      {"fig8", (2 + 2 + 1) * 5},         // D2 = 1e5, 3e5 on both tasks; 7e5 on cartpole only
      {"fig9", 3 * 1 * 4 * 5},           // M = 1..4
      {"paper-code", 4 * 3 * 5},         // Exp1's four tasks
      {"paper-code-fig7", 3 * 2 * 3 * 5},
      {"paper-lr-states", 2 * 3 * 5},     // cartpole and cheetah, fig4's methods
      {"pixels-cartpole", 1 * 3 * 3},   // fig4's methods from pixels on cartpole, 3 seeds
      {"pixels-cartpole-b32", 1 * 3 * 3},  // the same runs at batch 32
      {"smoke", 2 * 7 * 2},              // every method, two tasks, pixels and states, one seed
      {"states-100k", 6 * 4 * 5},        // fig4's and fig6's methods from states
      {"table1", 3},
  };
  const CostTable costs = load_cost_table(default_cost_table_path());
  std::set<std::string> seen;
  for (const std::string& name : preset_names()) {
    SCOPED_TRACE(name);
    seen.insert(name);
    const Preset preset = load_preset(name);
    EXPECT_FALSE(preset.description.empty());
    ASSERT_EQ(expected.count(name), 1u) << "a new preset: add its expected run count here";
    EXPECT_EQ(preset.runs.size(), expected.at(name));
    std::set<std::string> names;
    for (const PresetRun& run : preset.runs) names.insert(run.name);
    EXPECT_EQ(names.size(), preset.runs.size()) << "run names must be unique (they are directories)";
    const std::vector<PlannedRun> planned = plan_runs(preset.runs, &costs);  // throws on any bad key or value
    ASSERT_EQ(planned.size(), preset.runs.size());
    for (const PlannedRun& run : planned) {
      ASSERT_TRUE(run.cost.has_value());
      EXPECT_GT(run.cost->total_s(), 0.0) << run.run.name;
      EXPECT_EQ(run.prepared.settings.seed, run.run.config.get_int("run.seed"));
    }
  }
  for (const auto& [name, count] : expected) EXPECT_EQ(seen.count(name), 1u) << name << " is not shipped";
}

TEST(PresetCatalog, PaperTextLearningRatesPerTask) {
  const std::vector<PlannedRun> runs = plan_runs(load_preset("fig4").runs, nullptr);
  EXPECT_DOUBLE_EQ(agent_double(find_run(runs, "cheetah-run__sac__s1"), "critic_lr"), 1e-3);
  EXPECT_DOUBLE_EQ(agent_double(find_run(runs, "cartpole-swingup__sac_idm__s3"), "idm_lr"), 1e-3);
  EXPECT_DOUBLE_EQ(agent_double(find_run(runs, "reacher-easy__sac_avg__s2"), "actor_lr"), 1e-4);
  const PlannedRun& duplo = find_run(runs, "reach-duplo__sac_idm__s5");
  EXPECT_DOUBLE_EQ(agent_double(duplo, "encoder_lr"), 1e-4);
  EXPECT_EQ(duplo.prepared.settings.action_repeat, 2);
  EXPECT_EQ(duplo.prepared.settings.env_steps, 500000);
  EXPECT_EQ(duplo.prepared.settings.batch_size, 128);
  EXPECT_EQ(find_run(runs, "cartpole-swingup__sac__s1").prepared.settings.action_repeat, 8);
}

TEST(PresetCatalog, StateRunsStoreSkippedFramesForTheProbe) {
  const std::vector<PlannedRun> runs = plan_runs(load_preset("states-100k").runs, nullptr);
  const PlannedRun& sac = find_run(runs, "cheetah-run__sac__s1");
  EXPECT_EQ(sac.prepared.settings.obs, "states");
  EXPECT_EQ(sac.prepared.settings.env_steps, 100000);
  EXPECT_EQ(sac.prepared.settings.skipped_frames, "store");  // plain SAC never reads D2: kept for the probe
  EXPECT_GT(sac.prepared.settings.probe_samples, 0);
  EXPECT_EQ(sac.prepared.settings.frame_stack, 1);
  EXPECT_DOUBLE_EQ(agent_double(find_run(runs, "cartpole-swingup__sac_idm_aux__s2"), "critic_lr"), 1e-3);
}

TEST(PresetCatalog, PixelCartpoleRunsAreProbeableAndCheckpointOften) {
  const std::vector<PlannedRun> runs = plan_runs(load_preset("pixels-cartpole").runs, nullptr);
  const PlannedRun& sac = find_run(runs, "cartpole-swingup__sac__s3");
  EXPECT_EQ(sac.prepared.settings.obs, "pixels");
  EXPECT_EQ(sac.prepared.settings.action_repeat, 8);
  EXPECT_EQ(sac.prepared.settings.batch_size, 128);  // the paper's
  EXPECT_EQ(sac.prepared.settings.env_steps, 100000);
  EXPECT_EQ(sac.prepared.settings.skipped_frames, "store");  // plain SAC never reads D2: kept for the probe
  EXPECT_TRUE(sac.prepared.settings.physics);
  EXPECT_EQ(sac.prepared.settings.checkpoint_every, 5000);
  EXPECT_DOUBLE_EQ(agent_double(find_run(runs, "cartpole-swingup__sac_idm__s1"), "idm_lr"), 1e-3);
}

TEST(PresetCatalog, PixelCartpoleAtBatch32ChangesOnlyTheBatch) {
  const std::vector<PlannedRun> paper = plan_runs(load_preset("pixels-cartpole").runs, nullptr);
  const std::vector<PlannedRun> small = plan_runs(load_preset("pixels-cartpole-b32").runs, nullptr);
  ASSERT_EQ(small.size(), paper.size());
  for (const PlannedRun& run : small) {
    SCOPED_TRACE(run.run.name);
    const PlannedRun& same = find_run(paper, run.run.name);  // the same run names, so the same directories
    EXPECT_EQ(run.prepared.settings.batch_size, 32);
    EXPECT_EQ(same.prepared.settings.batch_size, 128);
    // Every resolved key but the batch is the paper preset's.
    Config with_paper_batch = run.prepared.config;
    with_paper_batch.set_int("train.batch_size", 128);
    EXPECT_EQ(with_paper_batch.to_toml(), same.prepared.config.to_toml());
  }
}

TEST(PresetCatalog, AFolderNamedAfterAPresetIsNotTakenForIt) {
  // `sweep --preset fig4 --out fig4` run again from the folder that holds the sweep.
  const auto folder = std::filesystem::temp_directory_path() / "skipframe_preset_cwd";
  std::filesystem::create_directories(folder / "fig4");
  const auto previous = std::filesystem::current_path();
  std::filesystem::current_path(folder);
  std::size_t runs = 0;
  EXPECT_NO_THROW(runs = load_preset("fig4").runs.size());
  std::filesystem::current_path(previous);
  EXPECT_EQ(runs, 6u * 3u * 5u);
  std::filesystem::remove_all(folder);
}

TEST(PresetCatalog, PaperCodeReadingDiffersWhereTheReferenceCodeDid) {
  const std::vector<PlannedRun> runs = plan_runs(load_preset("paper-code").runs, nullptr);
  EXPECT_DOUBLE_EQ(agent_double(find_run(runs, "cartpole-swingup__sac__s1"), "critic_lr"), 1e-4);
  EXPECT_DOUBLE_EQ(agent_double(find_run(runs, "cartpole-swingup__sac_idm__s1"), "critic_lr"), 1e-3);
  EXPECT_EQ(find_run(runs, "cartpole-swingup__sac__s1").prepared.settings.env_steps, 1000000);
  const PlannedRun& duplo = find_run(runs, "reach-duplo__sac__s1");
  EXPECT_EQ(duplo.prepared.settings.augmentation, "random_crop");
  EXPECT_DOUBLE_EQ(agent_double(duplo, "encoder_tau"), 0.01);
  EXPECT_EQ(duplo.prepared.settings.env_steps, 400000);
  EXPECT_EQ(find_run(runs, "cheetah-run__sac_idm__s1").prepared.settings.augmentation, "center_crop");

  const std::vector<PlannedRun> k = plan_runs(load_preset("paper-code-fig7").runs, nullptr);
  EXPECT_DOUBLE_EQ(agent_double(find_run(k, "cartpole-swingup__sac__K_2__s1"), "critic_lr"), 1e-4);
  EXPECT_DOUBLE_EQ(agent_double(find_run(k, "cartpole-swingup__sac__K_8__s1"), "critic_lr"), 1e-3);
  EXPECT_DOUBLE_EQ(agent_double(find_run(k, "cheetah-run__sac_idm__K_2__s1"), "critic_lr"), 1e-3);
}

TEST(PresetCatalog, AblationVariantsSetTheirSetting) {
  const std::vector<PlannedRun> k = plan_runs(load_preset("fig7").runs, nullptr);
  const PlannedRun& k2 = find_run(k, "cheetah-run__sac_idm__K_2__s4");
  EXPECT_EQ(k2.prepared.settings.action_repeat, 2);
  EXPECT_EQ(k2.prepared.settings.d2_capacity, 100000);  // (K - 1) * 1e5
  EXPECT_EQ(k2.prepared.settings.variant, "K=2");
  EXPECT_EQ(find_run(k, "ball_in_cup-catch__sac__K_8__s1").prepared.settings.action_repeat, 8);

  const std::vector<PlannedRun> d2 = plan_runs(load_preset("fig8").runs, nullptr);
  EXPECT_EQ(find_run(d2, "cartpole-swingup__sac_idm__D2_7e5__s1").prepared.settings.d2_capacity, 700000);
  EXPECT_EQ(find_run(d2, "ball_in_cup-catch__sac_idm__D2_1e5__s2").prepared.settings.d2_capacity, 100000);

  const std::vector<PlannedRun> m = plan_runs(load_preset("fig9").runs, nullptr);
  EXPECT_EQ(find_run(m, "cheetah-run__sac_idm__M_3__s1").prepared.settings.extra_updates, 3);
}

TEST(PresetCatalog, CostEstimatesFollowTheModel) {
  const CostTable costs = load_cost_table(default_cost_table_path());
  const std::vector<PlannedRun> runs = plan_runs(load_preset("fig4").runs, &costs);
  const RunCost sac = *find_run(runs, "cheetah-run__sac__s1").cost;
  const RunCost idm = *find_run(runs, "cheetah-run__sac_idm__s1").cost;
  // sac renders only decision frames, sac_idm all K; only the method has an IDM to pre-train.
  EXPECT_GT(idm.train_env_s, sac.train_env_s);
  EXPECT_EQ(sac.idm_pretrain_s, 0.0);
  EXPECT_GT(idm.idm_pretrain_s, 0.0);
  EXPECT_GT(idm.memory_bytes, sac.memory_bytes);  // D2's frames
  const std::vector<PlannedRun> m = plan_runs(load_preset("fig9").runs, &costs);
  EXPECT_GT(find_run(m, "cheetah-run__sac_idm__M_4__s1").cost->update_s,
            find_run(m, "cheetah-run__sac_idm__M_1__s1").cost->update_s);
}

Config parse(const std::string& text) { return Config::parse(text, "test preset"); }

TEST(PresetOverrides, ApplyToMatchingRunsInNameOrderAfterVariants) {
  const Preset preset = expand_preset(parse(R"(
tasks = ["cheetah-run", "reacher-easy"]
methods = ["sac", "sac_idm"]
agent = { critic_lr = 0.5 }
[[variant]]
name = "a"
agent = { critic_lr = 0.25 }
[[variant]]
name = "b"
[override.x]
tasks = ["reacher-easy"]
variants = ["a"]
agent = { critic_lr = 0.125 }
[override.y]
methods = ["sac_idm"]
tasks = ["reacher-easy"]
agent = { critic_lr = 0.0625 }
)"),
                                      "test");
  std::map<std::string, double> lr;
  for (const PresetRun& run : preset.runs) lr[run.name] = run.config.get_double("agent.critic_lr");
  EXPECT_EQ(lr.at("cheetah-run__sac__a__s1"), 0.25);
  EXPECT_EQ(lr.at("cheetah-run__sac__b__s1"), 0.5);
  EXPECT_EQ(lr.at("reacher-easy__sac__a__s1"), 0.125);
  EXPECT_EQ(lr.at("reacher-easy__sac__b__s1"), 0.5);
  EXPECT_EQ(lr.at("reacher-easy__sac_idm__a__s1"), 0.0625);  // y after x
  EXPECT_EQ(lr.at("reacher-easy__sac_idm__b__s1"), 0.0625);
}

TEST(PresetOverrides, RefuseNamesThatMatchNothingCouldEverMatch) {
  const std::string grid = "tasks = [\"cheetah-run\"]\nmethods = [\"sac\"]\n";
  EXPECT_THROW(expand_preset(parse(grid + "[override.x]\ntasks = [\"cheetah-walk\"]\nagent = { critic_lr = 1.0 }\n"), "t"),
               UsageError);
  EXPECT_THROW(expand_preset(parse(grid + "[override.x]\nvariants = [\"K=2\"]\nagent = { critic_lr = 1.0 }\n"), "t"),
               UsageError);
  EXPECT_THROW(expand_preset(parse(grid + "[override.x]\ntasks = [\"cheetah-run\"]\n"), "t"), UsageError);
  EXPECT_THROW(expand_preset(parse("tasks = [\"cheetah-run\"]\nmethods = [\"sac_ide\"]\n"), "t"), UsageError);
  try {
    expand_preset(parse(grid + "[override.x]\nmethods = [\"sac_idn\"]\nagent = { critic_lr = 1.0 }\n"), "t");
    FAIL();
  } catch (const UsageError& error) {
    EXPECT_NE(std::string(error.what()).find("'sac_idn' is not a method"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace skipframe
