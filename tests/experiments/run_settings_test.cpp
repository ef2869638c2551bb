// What a run accepts as settings, in process: the `settings` listing holds every key prepare_run
// accepts and nothing else, unknown keys in any section (and bare) get the nearest key, counts
// take 100k / 1M / 1.5e5, settings that mean "the task's default" take no placeholder value, and
// sweep grids expand to the cross product.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "agents/api/agent_registry.h"
#include "agents/api/relabeler_registry.h"
#include "augment/augmentation_registry.h"
#include "core/util/config.h"
#include "core/util/errors.h"
#include "experiments/run/training_run.h"
#include "experiments/sweep/preset.h"

namespace skipframe {
namespace {

Config base(const std::string& method, const std::string& obs) {
  Config config;
  config.set_string("run.task", "cartpole-swingup");
  config.set_string("run.method", method);
  config.set_string("run.obs", obs);
  return config;
}

std::string refusal(const Config& config) {
  try {
    prepare_run(config);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

// The keys another part (an agent the method does not use, ...) reads under `section`.
std::vector<std::string> foreign_keys(const std::string& section, const std::set<std::string>& listed) {
  std::vector<std::string> foreign;
  const auto add = [&](const std::vector<SettingDescription>& descriptions) {
    for (const SettingDescription& d : descriptions) {
      const std::string key = section + "." + d.key;
      if (!listed.count(key)) foreign.push_back(key);
    }
  };
  const std::vector<std::string> names = section == "agent"       ? agent_names()
                                         : section == "relabeler" ? relabeler_names()
                                                                  : augmentation_names();
  for (const std::string& name : names) {
    add(section == "agent" ? agent_settings(name) : section == "relabeler" ? relabeler_settings(name)
                                                                            : augmentation_settings(name));
  }
  return foreign;
}

TEST(SettableKeys, EveryListedKeyIsAcceptedAndNothingElse) {
  for (const std::string method : {"sac", "sac_idm", "rad_idm", "drq_idm", "sac_oracle"}) {
    for (const std::string obs : {"pixels", "states"}) {
      SCOPED_TRACE(method + " " + obs);
      const std::vector<SettableKey> keys = settable_keys(method, obs);
      std::set<std::string> listed;
      for (const SettableKey& k : keys) EXPECT_TRUE(listed.insert(k.key).second) << "listed twice: " << k.key;
      EXPECT_TRUE(listed.count("run.task") && listed.count("agent.critic_lr") && listed.count("env.action_repeat"));
      if (obs == "states") {
        for (const SettableKey& k : keys) EXPECT_NE(k.key.rfind("augment.", 0), 0u) << "augmentations apply to pixels";
      }
      // Each listed key, set to its default, is accepted (a derived default: to what it resolves to).
      const Config resolved = prepare_run(base(method, obs)).config;
      for (const SettableKey& k : keys) {
        const SettingDescription& d = k.description;
        if (k.key == "run.method" || k.key == "run.obs" || k.key == "run.task") continue;
        Config config = base(method, obs);
        const bool derived = d.type == "int" && d.default_value.find_first_not_of("-0123456789") != std::string::npos;
        if (derived) config.set_int(k.key, resolved.get_int(k.key));
        else if (d.type == "int") config.set_int(k.key, std::stoll(d.default_value));
        else if (d.type == "bool") config.set_bool(k.key, d.default_value == "true");
        else if (d.type == "float" && d.default_value != "auto") config.set_double(k.key, std::stod(d.default_value));
        else config.set_string(k.key, d.default_value);
        if (k.key == "train.batch_size") config.set_int("train.seed_agent_steps", std::stoll(d.default_value));
        EXPECT_EQ(refusal(config), "") << k.key << " = its default";
      }
      // And a key of a part this method does not use is refused.
      for (const char* section : {"agent", "relabeler", "augment"}) {
        for (const std::string& key : foreign_keys(section, listed)) {
          Config config = base(method, obs);
          config.set_int(key, 1);
          EXPECT_NE(refusal(config), "") << key << " is not listed, so it must be refused";
        }
      }
    }
  }
  EXPECT_THROW(settable_keys("sca", "states"), UsageError);
  EXPECT_THROW(settable_keys("sac", "rgb"), UsageError);
}

TEST(SettableKeys, UnknownKeysInEverySectionAndBareGetTheNearestKey) {
  const auto hint_for = [](const std::string& assignment, const std::string& obs = "pixels") {
    Config config = base("sac_idm", obs);
    config.set_from_text(assignment);
    return refusal(config);
  };
  EXPECT_NE(hint_for("critic_lr=0.1").find("did you mean 'agent.critic_lr'"), std::string::npos) << hint_for("critic_lr=0.1");
  EXPECT_NE(hint_for("run.critic_lr=0.1").find("did you mean 'agent.critic_lr'"), std::string::npos);
  EXPECT_NE(hint_for("agent.critc_lr=0.1").find("did you mean 'critic_lr'"), std::string::npos) << hint_for("agent.critc_lr=0.1");
  EXPECT_NE(hint_for("run.evl_every=10").find("did you mean 'run.eval_every'"), std::string::npos) << hint_for("run.evl_every=10");
  EXPECT_NE(hint_for("env.action_repet=4").find("did you mean 'env.action_repeat'"), std::string::npos);
  EXPECT_NE(hint_for("trian.batch_size=4").find("did you mean 'train.batch_size'"), std::string::npos)
      << hint_for("trian.batch_size=4");
  // Another part's key says whose it is.
  EXPECT_NE(hint_for("augment.pad=4").find("is a setting of augmentation random_shift"), std::string::npos)
      << hint_for("augment.pad=4");
  EXPECT_NE(hint_for("agent.q_augmentations=4").find("is a setting of agent drq"), std::string::npos)
      << hint_for("agent.q_augmentations=4");
  EXPECT_NE(hint_for("seed_agent_step=4").find("did you mean 'train.seed_agent_steps'"), std::string::npos)
      << hint_for("seed_agent_step=4");
  EXPECT_NE(hint_for("relabeler.window=4").find("relabeler"), std::string::npos);
}

TEST(SettableKeys, CountsTakeSuffixesAndExponents) {
  for (const auto& [text, steps] : std::vector<std::pair<std::string, int>>{
           {"100k", 100000}, {"1M", 1000000}, {"1.5e5", 150000}, {"2.5k", 2500}, {"150000", 150000}}) {
    Config config = base("sac", "states");
    config.set_from_text("run.env_steps=" + text);
    config.set_from_text("run.eval_every=" + text);
    const PreparedRun run = prepare_run(config);
    EXPECT_EQ(run.settings.env_steps, steps) << text;
    EXPECT_EQ(run.settings.eval_every, steps) << text;
  }
  Config fraction = base("sac", "states");
  fraction.set_from_text("run.env_steps=1.5");
  EXPECT_NE(refusal(fraction), "");
}

TEST(SettableKeys, TheTasksDefaultIsNoPlaceholderValue) {
  for (const std::string assignment :
       {"env.action_repeat=0", "env.frame_stack=0", "buffer.d2_capacity=0", "train.extra_updates=-1",
        "train.idm_pretrain_steps=-1"}) {
    Config config = base("sac_idm", "states");
    config.set_from_text(assignment);
    EXPECT_NE(refusal(config).find("is not allowed"), std::string::npos) << assignment << ": " << refusal(config);
  }
  // Left out, each is resolved, and the listing says from what.
  const PreparedRun run = prepare_run(base("sac_idm", "states"));
  EXPECT_EQ(run.settings.action_repeat, 8);  // cartpole's
  EXPECT_EQ(run.config.get_int("env.action_repeat"), 8);
  for (const SettableKey& k : settable_keys("sac_idm", "states")) {
    if (k.key == "env.action_repeat") {
      EXPECT_EQ(k.description.default_value, "the task's (skipframe tasks)");
    }
    if (k.key == "train.extra_updates") {
      EXPECT_EQ(k.description.default_value, "the method's (skipframe methods)");
    }
  }
}

// A string's grid label is its bare word, and the preset's own variants still select its runs.
TEST(SweepGrid, StringValuesNameRunsBareAndVariantsStillFilter) {
  const Config preset = Config::parse(
      "description = 'g'\ntasks = ['cartpole-swingup']\nmethods = ['sac_idm']\nseeds = [1]\n[run]\nobs = 'states'\n"
      "[[variant]]\nname = 'small'\nagent = { hidden_dim = 64 }\n[[variant]]\nname = 'large'\n",
      "g.toml");
  const Preset expanded = expand_preset(preset, "g");
  const std::vector<PresetRun> runs = expand_grid(expanded.runs, {"agent.idm_update=joint,sequential"});
  ASSERT_EQ(runs.size(), 4u);
  std::set<std::string> names;
  for (const PresetRun& run : runs) names.insert(run.name);
  EXPECT_TRUE(names.count("cartpole-swingup__sac_idm__small__idm_update=joint__s1")) << *names.begin();
  EXPECT_TRUE(names.count("cartpole-swingup__sac_idm__large__idm_update=sequential__s1")) << *names.rbegin();
  const std::vector<PresetRun> small = filter_runs(runs, {"run.variant=small"});
  ASSERT_EQ(small.size(), 2u);
  for (const PresetRun& run : small) EXPECT_EQ(run.config.get_int("agent.hidden_dim"), 64) << run.name;
  EXPECT_EQ(filter_runs(runs, {"run.variant=small,large"}).size(), 4u);
  EXPECT_EQ(filter_runs(runs, {"run.variant=small idm_update=joint"}).size(), 1u);
  EXPECT_EQ(filter_runs(runs, {"run.variant=medium"}).size(), 0u);
  EXPECT_EQ(filter_runs(runs, {"run.variant=sma"}).size(), 0u);  // a variant's name whole, not its beginning
}

TEST(SweepGrid, ExpandsToTheCrossProductNamedByItsValues) {
  const Config preset = Config::parse(
      "description = 'grid'\ntasks = ['cartpole-swingup']\nmethods = ['sac', 'sac_avg']\nseeds = [1, 2, 3, 4, 5]\n"
      "[run]\nobs = 'states'\n",
      "grid.toml");
  const Preset expanded = expand_preset(preset, "grid");
  ASSERT_EQ(expanded.runs.size(), 10u);
  std::vector<std::string> rest;
  const Preset three_seeds =
      apply_list_grids(expanded, {"agent.critic_lr=1e-3,1e-4", "seed=1,2,3", "train.batch_size=64,128"}, rest);
  ASSERT_EQ(rest, (std::vector<std::string>{"agent.critic_lr=1e-3,1e-4", "train.batch_size=64,128"}));
  ASSERT_EQ(three_seeds.runs.size(), 6u);
  const std::vector<PresetRun> runs = expand_grid(three_seeds.runs, rest);
  ASSERT_EQ(runs.size(), 2u * 2u * 3u * 2u);  // methods x learning rates x seeds x batch sizes
  std::set<std::string> names;
  for (const PresetRun& run : runs) EXPECT_TRUE(names.insert(run.name).second) << run.name;
  EXPECT_TRUE(names.count("cartpole-swingup__sac__critic_lr=0.001__batch_size=64__s1")) << *names.begin();
  EXPECT_TRUE(names.count("cartpole-swingup__sac_avg__critic_lr=0.0001__batch_size=128__s3"));
  for (const PresetRun& run : runs) {
    EXPECT_LE(run.config.get_int("run.seed"), 3);
    const std::string variant = run.config.get_string("run.variant");
    EXPECT_EQ(variant.rfind("critic_lr=", 0), 0u) << variant;
    EXPECT_NE(variant.find(" batch_size="), std::string::npos) << variant;
    EXPECT_EQ(variant.find("critic_lr=" + run.config.value_text("agent.critic_lr")), 0u) << variant;
    EXPECT_NO_THROW(prepare_run(run.config)) << run.name;
  }
  EXPECT_THROW(expand_grid(expanded.runs, {"agent.critic_lr"}), UsageError);
  EXPECT_THROW(apply_list_grids(expanded, {"seed=1,1"}, rest), UsageError);
  EXPECT_THROW(apply_list_grids(expanded, {"seed=x"}, rest), UsageError);
  EXPECT_THROW(expand_grid(expanded.runs, {"agent.critic_lr=1", "agent.critic_lr=2"}), UsageError);
  // A task grid expands the preset again: the new task's own overrides apply, not the old task's.
  const Config with_override = Config::parse(
      "description = 'o'\ntasks = ['cartpole-swingup']\nmethods = ['sac']\n[run]\nobs = 'states'\n"
      "[override.cheetah]\ntasks = ['cheetah-run']\nrun = { env_steps = 5000 }\n",
      "o.toml");
  const Preset cheetah = apply_list_grids(expand_preset(with_override, "o"), {"task=cheetah-run"}, rest);
  ASSERT_EQ(cheetah.runs.size(), 1u);
  EXPECT_EQ(cheetah.runs[0].config.get_string("run.task"), "cheetah-run");
  EXPECT_EQ(cheetah.runs[0].config.get_int("run.env_steps"), 5000);
  // Settings for every run cannot rename runs.
  std::vector<PresetRun> renamed = expanded.runs;
  EXPECT_THROW(apply_settings(renamed, {"run.seed=5"}), UsageError);
  // A whole render size below the video minimum still resolves (the video follows it).
  Config tiny_frames = Config::parse("[run]\ntask = 'cartpole-swingup'\nobs = 'states'\n[env]\nrender_size = 8\n", "t");
  EXPECT_EQ(prepare_run(tiny_frames).settings.video_size, 8);
  // Counts: 2.01k is 2010 whatever the float product.
  Config counts = Config::parse("[run]\ntask = 'cartpole-swingup'\nobs = 'states'\n", "c");
  counts.set_from_text("run.eval_every=2.01k");
  EXPECT_EQ(prepare_run(counts).settings.eval_every, 2010);
  // Settings from the command line are the most specific.
  std::vector<PresetRun> set = expanded.runs;
  apply_settings(set, {"agent.critic_lr=5e-4"});
  for (const PresetRun& run : set) EXPECT_EQ(run.config.get_double("agent.critic_lr"), 5e-4);
}

}  // namespace
}  // namespace skipframe
