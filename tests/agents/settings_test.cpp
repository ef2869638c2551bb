// Settings: every SacConfig key has a default and a doc, values are parsed and checked, unknown
// keys are refused naming the key, and a Config section feeds the table.
#include <gtest/gtest.h>
#include <torch/cuda.h>

#include <functional>

#include "agents/api/agent_registry.h"
#include "agents/sac/sac_config.h"
#include "agents/nn/torch_runtime.h"
#include "core/util/config.h"
#include "core/util/errors.h"

namespace skipframe {
namespace {

std::string usage_message(const std::function<void()>& f) {
  try {
    f();
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(SacSettings, DefaultsAreTheReferenceValues) {
  const SacConfig c;
  EXPECT_EQ(c.hidden_dim, 1024);
  EXPECT_EQ(c.feature_dim, 50);
  EXPECT_EQ(c.conv_layers, 4);
  EXPECT_EQ(c.conv_filters, 32);
  EXPECT_FALSE(c.encoder_tanh);
  EXPECT_DOUBLE_EQ(c.init_temperature, 0.1);
  EXPECT_DOUBLE_EQ(c.alpha_lr, 1e-4);
  EXPECT_DOUBLE_EQ(c.alpha_beta, 0.5);
  EXPECT_DOUBLE_EQ(c.critic_tau, 0.01);
  EXPECT_DOUBLE_EQ(c.encoder_tau, 0.05);
  EXPECT_EQ(c.actor_update_freq, 2);
  EXPECT_EQ(c.critic_target_update_freq, 2);
  EXPECT_DOUBLE_EQ(c.discount, 0.99);
  EXPECT_FALSE(c.target_entropy.has_value());
  EXPECT_DOUBLE_EQ(c.actor_log_std_min, -10.0);
  EXPECT_DOUBLE_EQ(c.actor_log_std_max, 2.0);
  EXPECT_EQ(c.idm_hidden_dim, 256);
  EXPECT_EQ(c.idm_hidden_layers, 1);
  EXPECT_EQ(c.idm_update, "sequential");
}

TEST(SacSettings, EveryKeyIsDescribedAndRoundTrips) {
  const auto descriptions = sac_settings().describe();
  EXPECT_GE(descriptions.size(), 30u);
  for (const auto& d : descriptions) {
    EXPECT_FALSE(d.doc.empty()) << d.key;
    EXPECT_FALSE(d.default_value.empty()) << d.key;
    EXPECT_EQ(d.key.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_"), std::string::npos) << d.key;
  }
  const SacConfig defaults;
  const SacConfig again = sac_settings().from_map(sac_settings().to_map(defaults));
  EXPECT_EQ(sac_settings().to_map(again), sac_settings().to_map(defaults));
  EXPECT_EQ(sac_settings().to_map(defaults).at("target_entropy"), "auto");
}

TEST(SacSettings, ParsesValuesAndRefusesUnknownKeysAndBadValues) {
  const SacConfig c = sac_settings().from_map(
      {{"critic_lr", "1e-4"}, {"encoder_tanh", "true"}, {"hidden_dim", "256"}, {"target_entropy", "-3.5"}, {"idm_update", "\"joint\""}});
  EXPECT_DOUBLE_EQ(c.critic_lr, 1e-4);
  EXPECT_TRUE(c.encoder_tanh);
  EXPECT_EQ(c.hidden_dim, 256);
  EXPECT_DOUBLE_EQ(*c.target_entropy, -3.5);
  EXPECT_EQ(c.idm_update, "joint");

  std::string m = usage_message([] { sac_settings().from_map({{"critic_lrr", "1e-3"}}); });
  EXPECT_NE(m.find("'critic_lrr'"), std::string::npos) << m;
  EXPECT_NE(m.find("critic_lr"), std::string::npos) << m;  // lists the known keys
  m = usage_message([] { sac_settings().from_map({{"critic_lr", "-1"}}); });
  EXPECT_NE(m.find("'critic_lr'"), std::string::npos) << m;
  EXPECT_NE(m.find("'-1'"), std::string::npos) << m;
  EXPECT_NE(m.find("> 0"), std::string::npos) << m;
  EXPECT_NE(usage_message([] { sac_settings().from_map({{"hidden_dim", "1.5"}}); }).find("'hidden_dim'"), std::string::npos);
  EXPECT_NE(usage_message([] { sac_settings().from_map({{"idm_update", "fast"}}); }).find("sequential"), std::string::npos);
  EXPECT_NE(usage_message([] { sac_settings().from_map({{"encoder_tanh", "yes"}}); }).find("true or false"), std::string::npos);
  SacConfig bad;
  bad.actor_log_std_min = 3.0;
  EXPECT_NE(usage_message([&] { validate(bad); }).find("actor_log_std_min"), std::string::npos);
}

TEST(SacSettings, FromAConfigSection) {
  const Config config = Config::parse("[agent]\ncritic_lr = 1e-4\nencoder_tanh = true\nidm_update = \"shared_forward\"\n[buffer]\nsize = 3\n", "test");
  const SacConfig c = sac_settings().from_map(section_settings(config, "agent"));
  EXPECT_DOUBLE_EQ(c.critic_lr, 1e-4);
  EXPECT_TRUE(c.encoder_tanh);
  EXPECT_EQ(c.idm_update, "shared_forward");
  EXPECT_EQ(agent_settings("sac").size(), sac_settings().describe().size());
}

TEST(TorchRuntime, ThreadsAndDevice) {
  TorchRuntimeSettings s = torch_runtime_settings().from_map({{"threads", "2"}, {"device", "cpu"}});
  apply_torch_runtime(s);
  EXPECT_EQ(torch_thread_count(), 2);
  s.threads = 1;
  apply_torch_runtime(s);
  EXPECT_EQ(torch_thread_count(), 1);
  EXPECT_NE(usage_message([] { torch_runtime_settings().from_map({{"device", "tpu"}}); }).find("'device'"), std::string::npos);
  if (!torch::cuda::is_available()) {
    const std::string m = usage_message([] { check_device("cuda"); });
    EXPECT_NE(m.find("CUDA is not available"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace skipframe
