// Methods by name: the shipped presets map to the right (agent, augmentation, relabeler, M), every
// registered one builds and runs one agent step of the trainer's call sequence, and unknown names
// are refused.
#include <gtest/gtest.h>

#include "tests/null_agent.h"

#include "agent_test_helpers.h"
#include "agents/api/agent_registry.h"
#include "agents/api/method.h"
#include "augment/augmentation.h"
#include "core/util/errors.h"

#include <algorithm>

namespace skipframe {
namespace {

const std::map<std::string, std::string> kSmall = {{"hidden_dim", "32"},   {"feature_dim", "16"}, {"conv_filters", "8"},
                                                   {"image_size", "32"},   {"idm_hidden_dim", "32"}};

TEST(MethodSpecs, TheShippedPresets) {
  const auto expect = [](const std::string& name, const std::string& augmentation, const std::string& relabeler,
                         const std::string& agent = "sac") {
    const MethodSpec& s = find_method(name);
    EXPECT_EQ(s.agent, agent) << name;
    EXPECT_EQ(s.augmentation, augmentation) << name;
    EXPECT_EQ(s.relabeler, relabeler) << name;
    EXPECT_EQ(s.extra_updates, 1) << name;
  };
  expect("sac", "center_crop", "none");
  expect("sac_avg", "center_crop", "average");
  expect("sac_idm", "center_crop", "idm");
  expect("sac_idm_aux", "center_crop", "idm_aux");
  expect("rad", "random_crop", "none");
  expect("rad_avg", "random_crop", "average");
  expect("rad_idm", "random_crop", "idm");
  expect("sac_avg_aux", "center_crop", "average_aux");
  expect("drq", "random_shift", "none", "drq");
  expect("drq_idm", "random_shift", "idm", "drq");
  // The paper's legend order leads the listing.
  const std::vector<std::string> names = method_names();
  EXPECT_EQ(std::vector<std::string>(names.begin(), names.begin() + 4),
            (std::vector<std::string>{"sac", "sac_avg", "sac_idm", "sac_idm_aux"}));
  EXPECT_LT(method_order("sac_idm"), method_order("rad"));
  EXPECT_THROW(find_method("no_such_method"), UsageError);
  const std::vector<std::string> agents = agent_names();
  for (const char* agent : {"sac", "drq"}) EXPECT_NE(std::find(agents.begin(), agents.end(), agent), agents.end()) << agent;
}

// One agent step as the trainer runs it (agents/api/method.h).
void agent_step(Method& method, std::int64_t index) {
  const AgentContext& c = dynamic_cast<SacAgent&>(*method.agent).context();
  const Metrics full = method.agent->update(testing::random_batch(c, 6, 10 + index), index);
  EXPECT_TRUE(full.count("critic_loss"));
  EXPECT_EQ(full.count("idm_loss") > 0, method.relabeler->needs().inverse_dynamics);
  for (int m = 0; m < method.spec.extra_updates; ++m) {
    if (method.relabeler->needs().skipped_frames) {
      TransitionBatch d2 = testing::random_batch(c, 6, 20 + index, true);
      d2.actions.clear();
      EXPECT_TRUE(method.relabeler->update_critic_on_skipped(d2).count("critic_loss"));
      EXPECT_EQ(d2.actions.size(), static_cast<std::size_t>(6 * c.action_dim));
    } else {
      EXPECT_TRUE(method.agent->update_critic(testing::random_batch(c, 6, 30 + index)).count("critic_loss"));
    }
  }
}

TEST(MakeMethod, EveryMethodBuildsAndRunsAnAgentStep) {
  for (const std::string& name : method_names()) {
    SCOPED_TRACE(name);
    Method method = make_method(name, testing::small_pixel_context("ignored"), kSmall);
    auto& agent = dynamic_cast<SacAgent&>(*method.agent);
    EXPECT_EQ(agent.augmentation()->name(), method.spec.augmentation);
    EXPECT_EQ(agent.has_inverse_dynamics(), method.relabeler->needs().inverse_dynamics);
    if (method.relabeler->needs().inverse_dynamics) {
      for (int i = 0; i < 2; ++i) method.relabeler->fit(testing::random_batch(agent.context(), 6, 40 + i));  // pre-training
    }
    agent_step(method, 0);
    agent_step(method, 1);
    EXPECT_EQ(agent.full_updates(), 2);
    EXPECT_EQ(agent.critic_updates(), 4);
  }
}

TEST(MakeMethod, StateObservationsIgnoreTheCrop) {
  Method method = make_method("rad_idm", testing::state_context(5, 1), kSmall);
  EXPECT_EQ(dynamic_cast<SacAgent&>(*method.agent).augmentation(), nullptr);
  agent_step(method, 0);
}

TEST(MakeMethod, IdmUpdateModesAllTrainTheEncoderAndIdm) {
  for (const std::string mode : {"sequential", "shared_forward", "joint"}) {
    SCOPED_TRACE(mode);
    auto settings = kSmall;
    settings["idm_update"] = mode;
    Method method = make_method("sac_idm", testing::small_pixel_context(), settings);
    auto& agent = dynamic_cast<SacAgent&>(*method.agent);
    const auto encoder = testing::snapshot(agent.encoder());
    const auto idm = testing::snapshot(*agent.inverse_dynamics());
    const Metrics m = agent.update(testing::random_batch(agent.context(), 6, 1), 1);
    EXPECT_TRUE(m.count("idm_loss") && m.count("critic_loss"));
    EXPECT_EQ(testing::changed(encoder, agent.encoder()).size(), encoder.size());
    EXPECT_EQ(testing::changed(idm, *agent.inverse_dynamics()).size(), idm.size());
    EXPECT_EQ(agent.idm_updates(), 1);
    EXPECT_EQ(agent.critic_updates(), 1);
  }
}

TEST(MakeMethod, SharedForwardMatchesSequentialToFirstOrder) {
  // shared_forward evaluates both losses at the same weights; one step apart it stays close to the
  // reference order (the IDM step moves the encoder by ~lr before the critic's gradient is taken).
  auto settings = kSmall;
  Method sequential = make_method("sac_idm", testing::small_pixel_context(), settings);
  settings["idm_update"] = "shared_forward";
  Method shared = make_method("sac_idm", testing::small_pixel_context(), settings);
  auto& a = dynamic_cast<SacAgent&>(*sequential.agent);
  auto& b = dynamic_cast<SacAgent&>(*shared.agent);
  const TransitionBatch batch = testing::random_batch(a.context(), 6, 1);
  a.update(batch, 1);
  b.update(batch, 1);
  EXPECT_LT(testing::max_abs_diff(*a.inverse_dynamics(), *b.inverse_dynamics()), 1e-5);  // same IDM gradient
  const double diff = testing::max_abs_diff(a.critic(), b.critic());
  EXPECT_GT(diff, 0.0);
  EXPECT_LT(diff, 4e-3);  // each agent moves a parameter by at most two Adam steps of lr 1e-3
}

TEST(MakeMethod, RefusesUnknownNamesAndKeys) {
  EXPECT_THROW(make_method("sac_nonexistent", testing::small_pixel_context()), UsageError);
  EXPECT_THROW(make_method("sac", testing::small_pixel_context(), {{"learning_rate", "1"}}), UsageError);
  MethodSpec spec = find_method("sac");
  spec.augmentation = "mixup";
  EXPECT_THROW(make_method(spec, testing::small_pixel_context()), UsageError);
  spec = find_method("sac");
  spec.augmentation = "random_shift";  // any augmentation by name, beyond the presets
  MethodSettings small;
  small.agent = kSmall;
  Method shifted = make_method(spec, testing::small_pixel_context(), small);
  EXPECT_EQ(dynamic_cast<SacAgent&>(*shifted.agent).augmentation()->name(), "random_shift");
}

TEST(MakeMethod, AWrongAgentRelabelerPairingFailsWhenTheMethodIsBuilt) {
  // An agent that cannot carry an IDM (NullAgent), paired with a relabeler that needs one.
  static const AgentRegistration registration{
      "no_idm_agent", [] { return std::vector<SettingDescription>{}; },
      [](const AgentContext&, const AgentBuildOptions&) { return std::make_unique<testing::NullAgent>(); }};
  MethodSpec spec = find_method("sac_idm");
  spec.agent = "no_idm_agent";
  try {
    make_method(spec, testing::state_context(3, 1));
    FAIL() << "built";
  } catch (const UsageError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("'idm'"), std::string::npos) << message;
    EXPECT_NE(message.find("'no_idm_agent'"), std::string::npos) << message;
  }
  spec.relabeler = "average";  // needs nothing of the agent
  EXPECT_NO_THROW(make_method(spec, testing::state_context(3, 1)));
}

TEST(Drq, WithOneAugmentationEachItIsSacExactly) {
  // DrQ's target and loss are the means over K and M draws: one draw each is SAC's critic step.
  const AgentContext context = testing::small_pixel_context("random_shift");
  std::map<std::string, std::string> one = kSmall;
  one["target_augmentations"] = "1";
  one["q_augmentations"] = "1";
  AgentBuildOptions sac_options, drq_options;
  sac_options.settings = kSmall;
  drq_options.settings = one;
  AgentContext shifted = context;
  shifted.augmentation = "random_shift";
  const auto sac = make_agent("sac", shifted, sac_options);
  const auto drq = make_agent("drq", shifted, drq_options);
  auto two_options = drq_options;
  two_options.settings["target_augmentations"] = "2";
  two_options.settings["q_augmentations"] = "2";
  const auto drq2 = make_agent("drq", shifted, two_options);
  for (int i = 0; i < 3; ++i) {
    const TransitionBatch batch = testing::random_batch(context, 6, 50 + i);
    sac->update(batch, i);
    drq->update(batch, i);
    drq2->update(batch, i);
  }
  auto& s = dynamic_cast<SacAgent&>(*sac);
  EXPECT_EQ(testing::max_abs_diff(s.critic(), dynamic_cast<SacAgent&>(*drq).critic()), 0.0);
  EXPECT_EQ(testing::max_abs_diff(s.actor(), dynamic_cast<SacAgent&>(*drq).actor()), 0.0);
  EXPECT_GT(testing::max_abs_diff(s.critic(), dynamic_cast<SacAgent&>(*drq2).critic()), 0.0);
}

}  // namespace
}  // namespace skipframe
