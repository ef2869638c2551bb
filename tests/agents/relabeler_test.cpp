// Relabelers: the window average reproduces ((K - l) a_t + l a_{t+K}) / K exactly; `none` never
// labels; the idm relabelers reach the agent's IDM and refuse agents without one.
#include <gtest/gtest.h>

#include "agent_test_helpers.h"
#include "agents/average_relabeler.h"
#include "agents/relabeler_registry.h"
#include "core/errors.h"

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
    AverageRelabeler relabeler;
    SacAgent unused(testing::state_context(2, 3), testing::small_config());
    relabeler.relabel(b, unused);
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
  EXPECT_THROW(fill_window_average_actions(d1), std::invalid_argument);
}

TEST(Relabelers, RegistryNamesAndRoles) {
  EXPECT_EQ(relabeler_names(), (std::vector<std::string>{"none", "average", "idm", "idm_aux"}));
  const auto none = make_relabeler("none");
  const auto average = make_relabeler("average");
  const auto idm = make_relabeler("idm");
  const auto aux = make_relabeler("idm_aux");
  EXPECT_FALSE(none->uses_skipped_frames());
  EXPECT_TRUE(average->uses_skipped_frames());
  EXPECT_TRUE(idm->uses_skipped_frames());
  EXPECT_FALSE(aux->uses_skipped_frames());
  EXPECT_FALSE(none->needs_inverse_dynamics() || average->needs_inverse_dynamics());
  EXPECT_TRUE(idm->needs_inverse_dynamics() && aux->needs_inverse_dynamics());
  EXPECT_EQ(aux->name(), "idm_aux");
  EXPECT_THROW(make_relabeler("oracle"), UsageError);

  SacAgent plain(testing::state_context(3, 1), testing::small_config(false));
  TransitionBatch d2 = testing::random_batch(plain.context(), 4, 1, true);
  EXPECT_THROW(none->relabel(d2, plain), std::logic_error);
  try {
    idm->relabel(d2, plain);
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("'idm'"), std::string::npos);
  }
}

TEST(Relabelers, IdmFitTrainsTheIdmAndTheEncoderOnly) {
  SacAgent agent(testing::small_pixel_context(), testing::small_config(true));
  const TransitionBatch d1 = testing::random_batch(agent.context(), 8, 3);
  const auto idm = testing::snapshot(*agent.inverse_dynamics());
  const auto critic = testing::snapshot(agent.critic());
  const auto actor = testing::snapshot(agent.actor());
  const Metrics m = make_relabeler("idm")->fit(d1, agent);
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
