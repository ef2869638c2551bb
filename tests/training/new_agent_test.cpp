// docs/extending.md's agent not built on SAC, compiled: a second agent, written outside agents/ and added
// with one registration line, trained by the same OffPolicyTrainer through the same `train` code
// path (prepare_run / execute_run) as the shipped SAC.
//
// The agent is a deliberately small deterministic actor-critic from states (DDPG-like): a linear
// tanh policy, one Q network, exploration by Gaussian noise, an EMA target. It is not meant to be
// good; it is meant to exercise every seam an agent has.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <ATen/CPUGeneratorImpl.h>

#include <cmath>

#include "agents/api/agent_registry.h"
#include "core/util/csv_table.h"
#include "experiments/run/training_run.h"
#include "run_fixtures.h"

namespace skipframe {
namespace {

struct TinySettings {
  int hidden_dim = 32;
  double lr = 1e-3;
  double exploration_noise = 0.3;
  double discount = 0.99;
  double tau = 0.05;
};

const SettingsTable<TinySettings>& tiny_settings() {
  static const SettingsTable<TinySettings> table = [] {
    SettingsTable<TinySettings> t("tiny agent setting");
    t.add("hidden_dim", &TinySettings::hidden_dim, 1, 4096, "Q network width");
    t.add("lr", &TinySettings::lr, "> 0", [](double v) { return v > 0; }, "Adam learning rate (actor and critic)");
    t.add("exploration_noise", &TinySettings::exploration_noise, ">= 0", [](double v) { return v >= 0; },
          "std of the Gaussian added to the policy when acting");
    t.add("discount", &TinySettings::discount, "in [0, 1]", [](double v) { return v >= 0 && v <= 1; }, "discount");
    t.add("tau", &TinySettings::tau, "in (0, 1]", [](double v) { return v > 0 && v <= 1; }, "target EMA rate");
    return t;
  }();
  return table;
}

class TinyActorCritic : public Agent {
 public:
  TinyActorCritic(const AgentContext& context, const TinySettings& settings)
      : settings_(settings), action_dim_(context.action_dim), obs_dim_(context.channels) {
    if (context.kind != ObservationKind::States) usage_error("the tiny agent learns from states only");
    torch::manual_seed(static_cast<std::uint64_t>(context.seed));
    actor_ = torch::nn::Linear(obs_dim_, action_dim_);
    critic_ = make_q();
    target_ = make_q();
    copy_into(*target_, *critic_, 1.0);
    actor_optimizer_ = std::make_unique<torch::optim::Adam>(actor_->parameters(), torch::optim::AdamOptions(settings.lr));
    critic_optimizer_ =
        std::make_unique<torch::optim::Adam>(critic_->parameters(), torch::optim::AdamOptions(settings.lr));
    generator_ = torch::make_generator<at::CPUGeneratorImpl>(context.seed);
  }

  std::vector<double> act(const Observation& observation, ActMode mode) override {
    torch::NoGradGuard no_grad;
    const torch::Tensor obs = states(observation.states, 1);
    torch::Tensor action = torch::tanh(actor_->forward(obs));
    if (mode == ActMode::Sample) {
      action = (action + settings_.exploration_noise * at::randn(action.sizes(), generator_)).clamp(-1, 1);
    }
    const torch::Tensor host = action.to(torch::kDouble).contiguous();
    return std::vector<double>(host.data_ptr<double>(), host.data_ptr<double>() + host.numel());
  }

  Metrics update(const TransitionBatch& batch, std::int64_t) override {
    Metrics metrics = update_critic(batch);
    const torch::Tensor obs = states(batch.obs_states, batch.batch_size);
    const torch::Tensor actor_loss = -q(critic_, obs, torch::tanh(actor_->forward(obs))).mean();
    actor_optimizer_->zero_grad();
    actor_loss.backward();
    actor_optimizer_->step();
    copy_into(*target_, *critic_, settings_.tau);
    metrics["actor_loss"] = actor_loss.item<double>();
    ++full_updates;
    return metrics;
  }

  Metrics update_critic(const TransitionBatch& batch) override {
    const int b = batch.batch_size;
    const torch::Tensor obs = states(batch.obs_states, b), next = states(batch.next_obs_states, b);
    const torch::Tensor action = torch::from_blob(const_cast<float*>(batch.actions.data()), {b, action_dim_}).clone();
    const torch::Tensor reward = torch::from_blob(const_cast<float*>(batch.rewards.data()), {b, 1}).clone();
    const torch::Tensor not_done = torch::from_blob(const_cast<float*>(batch.not_done.data()), {b, 1}).clone();
    torch::Tensor target;
    {
      torch::NoGradGuard no_grad;
      target = reward + not_done * settings_.discount * q(target_, next, torch::tanh(actor_->forward(next)));
    }
    const torch::Tensor loss = torch::mse_loss(q(critic_, obs, action), target);
    critic_optimizer_->zero_grad();
    loss.backward();
    critic_optimizer_->step();
    ++critic_updates;
    return {{"critic_loss", loss.item<double>()}};
  }

  std::vector<std::string> metric_names() const override { return {"critic_loss", "actor_loss"}; }
  std::vector<std::string> critic_metric_names() const override { return {"critic_loss"}; }

  void save(const std::string& path) const override {
    torch::serialize::OutputArchive archive;
    torch::serialize::OutputArchive actor, critic, target;
    actor_->save(actor);
    critic_->save(critic);
    target_->save(target);
    archive.write("actor", actor);
    archive.write("critic", critic);
    archive.write("target", target);
    archive.save_to(path);
  }

  void load(const std::string& path) override {
    torch::serialize::InputArchive archive, actor, critic, target;
    archive.load_from(path);
    archive.read("actor", actor);
    archive.read("critic", critic);
    archive.read("target", target);
    actor_->load(actor);
    critic_->load(critic);
    target_->load(target);
  }

  // Counted for the test: what the trainer asked of this agent.
  static inline std::int64_t full_updates = 0, critic_updates = 0;

 private:
  torch::nn::Sequential make_q() const {
    return torch::nn::Sequential(torch::nn::Linear(obs_dim_ + action_dim_, settings_.hidden_dim), torch::nn::ReLU(),
                                 torch::nn::Linear(settings_.hidden_dim, 1));
  }
  static torch::Tensor q(torch::nn::Sequential& net, const torch::Tensor& obs, const torch::Tensor& action) {
    return net->forward(torch::cat({obs, action}, 1));
  }
  static void copy_into(torch::nn::Module& target, torch::nn::Module& source, double tau) {
    torch::NoGradGuard no_grad;
    const auto to = target.parameters(), from = source.parameters();
    for (std::size_t i = 0; i < to.size(); ++i) to[i].mul_(1 - tau).add_(from[i], tau);
  }
  torch::Tensor states(const std::vector<float>& values, int rows) const {
    return torch::from_blob(const_cast<float*>(values.data()), {rows, obs_dim_}).clone();
  }

  TinySettings settings_;
  int action_dim_, obs_dim_;
  torch::nn::Linear actor_{nullptr};
  torch::nn::Sequential critic_{nullptr}, target_{nullptr};
  std::unique_ptr<torch::optim::Adam> actor_optimizer_, critic_optimizer_;
  at::Generator generator_;
};

// The one registration line.
const AgentRegistration register_tiny{
    "tiny_actor_critic", [] { return tiny_settings().describe(); },
    [](const AgentContext& context, const AgentBuildOptions& options) -> std::unique_ptr<Agent> {
      return std::make_unique<TinyActorCritic>(context, tiny_settings().from_map(options.settings));
    }};

// A column's values as numbers ("nan" included: train.csv marks metrics no update produced so).
std::vector<double> column_values(const CsvTable& table, const std::string& name) {
  std::vector<double> values;
  const std::size_t column = table.column(name);
  for (std::size_t row = 0; row < table.row_count(); ++row) values.push_back(std::stod(table.text(row, column)));
  return values;
}

Config tiny_agent_run() {
  Config config;
  config.set_string("run.task", "cartpole-swingup");
  config.set_string("run.method", "sac");  // plain relabeler: M extra updates from D1
  config.set_string("method.agent", "tiny_actor_critic");
  config.set_string("run.obs", "states");
  config.set_int("run.seed", 3);
  config.set_int("run.env_steps", 2000);
  config.set_int("run.eval_every", 1000);
  config.set_int("run.eval_episodes", 1);
  config.set_int("run.log_every", 500);
  config.set_int("train.seed_agent_steps", 50);
  config.set_int("train.batch_size", 32);
  config.set_int("agent.hidden_dim", 16);
  return config;
}

TEST(NewAgent, IsListedWithItsSettings) {
  const std::vector<std::string> names = agent_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "tiny_actor_critic"), names.end());
  const std::vector<SettingDescription> keys = agent_settings("tiny_actor_critic");
  ASSERT_EQ(keys.size(), 5u);
  EXPECT_EQ(keys[0].key, "hidden_dim");
  EXPECT_THROW(AgentRegistration("tiny_actor_critic", [] { return tiny_settings().describe(); }, nullptr), UsageError);
}

TEST(NewAgent, TrainsThroughTheSameTrainer) {
  TinyActorCritic::full_updates = TinyActorCritic::critic_updates = 0;
  const PreparedRun run = prepare_run(tiny_agent_run());
  // Its own keys were filled in with its defaults, next to the preset's value.
  EXPECT_EQ(run.config.get_int("agent.hidden_dim"), 16);
  EXPECT_DOUBLE_EQ(run.config.get_double("agent.exploration_noise"), 0.3);
  const auto dir = testing::fresh_run_dir("new_agent");
  const TrainingSummary summary = execute_run(run, dir);

  // cartpole's K = 8: 2000 env steps = 250 agent steps, 50 of them seed steps; each later step is
  // one full update and M = 1 extra critic-only update.
  EXPECT_EQ(summary.env_steps, 2000);
  EXPECT_EQ(summary.agent_steps, 250);
  EXPECT_EQ(TinyActorCritic::full_updates, 200);
  EXPECT_EQ(TinyActorCritic::critic_updates, 400);  // inside the 200 full updates, and 200 extra ones
  EXPECT_EQ(summary.updates, 400);

  const CsvTable eval = CsvTable::read(dir / "eval.csv");
  EXPECT_EQ(column_values(eval, "env_step"), (std::vector<double>{0, 1000, 2000}));
  for (const double value : column_values(eval, "episode_return_mean")) EXPECT_TRUE(std::isfinite(value));
  // Rows every 500 env steps; the first (at 504, agent step 63) already follows 13 updates.
  const CsvTable train = CsvTable::read(dir / "train.csv");
  ASSERT_EQ(train.row_count(), 4u);
  for (const std::string metric : {"critic_loss", "actor_loss"}) {
    for (const double value : column_values(train, metric)) EXPECT_TRUE(std::isfinite(value)) << metric;
  }
  // The columns are this agent's metrics, not SAC's.
  EXPECT_FALSE(train.find_column("alpha").has_value());
  for (const double value : column_values(train, "extra_critic_loss")) EXPECT_TRUE(std::isfinite(value));
  EXPECT_TRUE(std::filesystem::exists(dir / "summary.json"));
  const std::string config_text = testing::slurp(dir / "config.toml");
  EXPECT_NE(config_text.find("tiny_actor_critic"), std::string::npos);
}

}  // namespace
}  // namespace skipframe
