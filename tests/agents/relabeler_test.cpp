// Relabelers: the window average reproduces ((K - l) a_t + l a_{t+K}) / K exactly; `none` never
// labels; each declares what it needs; the idm relabelers are bound to the agent's IDM and refuse,
// when bound, an agent without one, naming both.
#include <gtest/gtest.h>

#include "agent_test_helpers.h"
#include "agents/relabelers/average_relabeler.h"
#include "agents/api/relabeler_registry.h"

#include <algorithm>
#include "core/util/errors.h"

namespace skipframe {
namespace {

TEST(AverageRelabeler, ReproducesTheWindowFormulaExactly) {
  for (int k : {2, 4, 8}) {
    TransitionBatch b;
    b.batch_size = (k - 1) * 5;
    b.action_dim = 3;
    std::mt19937 rng(k);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    std::vector<int> l_of_row;
    for (int i = 0; i < b.batch_size; ++i) {
      const int l = 1 + i % (k - 1);
      l_of_row.push_back(l);
      b.window_first_weights.push_back(static_cast<float>(k - l) / static_cast<float>(k));
      for (int j = 0; j < b.action_dim; ++j) {
        b.window_first_actions.push_back(unit(rng));
        b.window_second_actions.push_back(unit(rng));
      }
    }
    AverageRelabeler relabeler(false);
    SacAgent unused(testing::state_context(2, 3), testing::small_config());
    relabeler.bind(unused, "sac");
    relabeler.label(b);
    ASSERT_EQ(b.actions.size(), b.window_first_actions.size());
    for (int i = 0; i < b.batch_size; ++i) {
      for (int j = 0; j < b.action_dim; ++j) {
        const std::size_t idx = static_cast<std::size_t>(i) * b.action_dim + j;
        const int l = l_of_row[i];
        // The mean of the K per-env-step actions: K - l copies of a_t, l copies of a_{t+K}.
        const double window_mean =
            ((k - l) * static_cast<double>(b.window_first_actions[idx]) + l * static_cast<double>(b.window_second_actions[idx])) / k;
        EXPECT_EQ(b.actions[idx], static_cast<float>(window_mean)) << "K=" << k << " l=" << l;
      }
    }
  }
}

TEST(AverageRelabeler, RefusesBatchesWithoutWindows) {
  TransitionBatch d1 = testing::random_batch(testing::state_context(2, 1), 4, 1);
  AverageRelabeler relabeler(false);
  EXPECT_THROW(relabeler.label(d1), std::invalid_argument);
}

TEST(Relabelers, TheBuiltInsAreRegisteredWithTheirNeeds) {
  const std::vector<std::string> names = relabeler_names();
  for (const char* name : {"none", "average", "average_aux", "idm", "idm_aux"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  }
  const auto none = make_relabeler("none");
  const auto average = make_relabeler("average");
  const auto idm = make_relabeler("idm");
  const auto aux = make_relabeler("idm_aux");
  EXPECT_FALSE(none->needs().skipped_frames);
  EXPECT_TRUE(average->needs().skipped_frames);
  EXPECT_TRUE(idm->needs().skipped_frames);
  EXPECT_FALSE(aux->needs().skipped_frames);
  EXPECT_FALSE(none->needs().inverse_dynamics || average->needs().inverse_dynamics);
  EXPECT_TRUE(idm->needs().inverse_dynamics && aux->needs().inverse_dynamics);
  EXPECT_TRUE(make_relabeler("average_aux")->needs().inverse_dynamics);
  EXPECT_EQ(aux->name(), "idm_aux");
  try {
    make_relabeler("idn");
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'idm'"), std::string::npos) << e.what();
  }
}

TEST(Relabelers, BindingRefusesAnAgentWithoutWhatTheRelabelerNeeds) {
  SacAgent plain(testing::state_context(3, 1), testing::small_config(false));
  TransitionBatch d2 = testing::random_batch(plain.context(), 4, 1, true);
  const auto none = make_relabeler("none");
  none->bind(plain, "sac");
  EXPECT_THROW(none->label(d2), std::logic_error);
  for (const char* name : {"idm", "idm_aux", "average_aux"}) {
    try {
      make_relabeler(name)->bind(plain, "plain_sac");
      FAIL() << name;
    } catch (const UsageError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(std::string("'") + name + "'"), std::string::npos) << message;
      EXPECT_NE(message.find("'plain_sac'"), std::string::npos) << message;
    }
  }
  // Used before bind(): a programming error, not a user's.
  EXPECT_THROW(make_relabeler("idm")->label(d2), std::logic_error);
}

TEST(Relabelers, IdmFitTrainsTheIdmAndTheEncoderOnly) {
  SacAgent agent(testing::small_pixel_context(), testing::small_config(true));
  const TransitionBatch d1 = testing::random_batch(agent.context(), 8, 3);
  const auto idm = testing::snapshot(*agent.inverse_dynamics());
  const auto critic = testing::snapshot(agent.critic());
  const auto actor = testing::snapshot(agent.actor());
  const auto relabeler = make_relabeler("idm");
  relabeler->bind(agent, "sac");
  const Metrics m = relabeler->fit(d1);
  EXPECT_TRUE(m.count("idm_loss"));
  EXPECT_EQ(testing::changed(idm, *agent.inverse_dynamics()).size(), idm.size());
  for (const std::string& name : testing::changed(critic, agent.critic())) {
    EXPECT_EQ(name.rfind("encoder.", 0), 0u) << name << " moved";  // the Q networks stay
  }
  EXPECT_FALSE(testing::changed(critic, agent.critic()).empty());
  EXPECT_TRUE(testing::changed(actor, agent.actor()).empty());
  EXPECT_EQ(agent.idm_updates(), 1);
}

}  // namespace
}  // namespace skipframe
