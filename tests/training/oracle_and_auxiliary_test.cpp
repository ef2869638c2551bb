// The claim's new methods: the oracle relabeler (labels searched on the simulator when a window
// closes, stored with the transition), sac_avg_aux (window-average labels with the IDM auxiliary
// loss on the encoder) and agent.idm_updates (extra IDM steps on fresh D1 batches); and the
// probe's d1 view.
#include <gtest/gtest.h>

#include "tests/null_agent.h"

#include <cmath>
#include <random>
#include <set>

#include "agents/api/method.h"
#include "agents/api/relabeler_registry.h"
#include "agents/sac/sac_agent.h"
#include "buffers/replay_store.h"
#include "core/trainer/off_policy_trainer.h"
#include "core/trainer/pseudo_action_probe.h"
#include "envs/action_repeat.h"
#include "envs/dmc_env.h"
#include "experiments/run/training_run.h"
#include "run_fixtures.h"

namespace skipframe {
namespace {

// A cartpole store with stored labels, filled by `policy` and labelled by the oracle as the
// trainer does: after every agent step.
template <typename Policy>
void fill_labelled(ReplayStore& store, DmcEnv& env, Relabeler& oracle, int k, int agent_steps, Policy policy) {
  ActionRepeat repeat(env, k);
  store.begin_episode(repeat.reset(7));
  for (int i = 0; i < agent_steps; ++i) {
    std::vector<double> action = policy(i);
    for (double& value : action) value = static_cast<double>(static_cast<float>(value));
    const AgentStep step = repeat.step(action);
    store.add_agent_step(step);
    oracle.on_windows_closed();
    if (step.last) store.begin_episode(repeat.reset());
  }
}

ReplayOptions labelled_options(const EnvSpec& spec, int k) {
  ReplayOptions options = replay_options_for(spec, k);
  options.frame_stack = 1;
  options.physics_state_dim = spec.physics_state_dim;
  options.stored_labels = true;
  options.d1_capacity = 10000;
  options.d2_capacity = 10000;
  return options;
}

// A cartpole env to fill a store from, a second one for the oracle to replay windows on, the
// store with stored labels, and the oracle bound and attached to them.
struct OracleSetup {
  explicit OracleSetup(int k)
      : env(make_env("cartpole-swingup", EnvOptions{})),
        simulator(make_env("cartpole-swingup", EnvOptions{})),
        store(labelled_options(env->spec(), k)),
        oracle(make_relabeler("oracle")) {
    oracle->bind(agent, "null");
    oracle->attach({&store, simulator.get()});
  }
  std::unique_ptr<DmcEnv> env, simulator;
  ReplayStore store;
  testing::NullAgent agent;
  std::unique_ptr<Relabeler> oracle;
};

TEST(OracleRelabeler, OnAWindowOneConstantActionExplainsItsLabelIsThatAction) {
  const int k = 4;
  OracleSetup setup(k);
  ReplayStore& store = setup.store;
  Relabeler* oracle = setup.oracle.get();
  // Two agent steps in a row with the same action: every window between them held that action
  // for all K steps, a D1-like window.
  const std::vector<double> held = {0.375, 0.375, -0.625, -0.625, 0.125, 0.125, 0.875, 0.875, -0.25, -0.25};
  fill_labelled(store, *setup.env, *oracle, k, static_cast<int>(held.size()), [&](int i) { return std::vector<double>{held[i]}; });
  ASSERT_GT(store.d2_size(), 0);
  EXPECT_EQ(store.next_unlabelled(), store.d2_end_id());  // every window labelled when it closed
  std::vector<std::int64_t> positions;
  for (std::int64_t p = 0; p < store.d2_size(); ++p) positions.push_back(p);
  TransitionBatch batch;
  store.gather(ReplayView::D2, positions, batch);
  int constant_windows = 0;
  for (int i = 0; i < batch.batch_size; ++i) {
    if (batch.window_first_actions[i] != batch.window_second_actions[i]) continue;
    ++constant_windows;
    // The search's bracket shrinks to 0.618^20 of the range [-1, 1]: 1.3e-4.
    EXPECT_NEAR(batch.stored_labels[i], batch.window_first_actions[i], 2e-4) << "window " << i;
  }
  EXPECT_GE(constant_windows, 3 * (k - 1));
  // label() hands the stored labels out as the batch's actions.
  oracle->label(batch);
  EXPECT_EQ(batch.actions, batch.stored_labels);
}

TEST(OracleRelabeler, OnSwitchingWindowsItBeatsEveryCandidateButTheRecordedSequence) {
  OracleSetup setup(8);
  // Hard switches: the action flips sign at every decision, so no window holds one action.
  fill_labelled(setup.store, *setup.env, *setup.oracle, 8, 120, [](int i) { return std::vector<double>{i % 2 == 0 ? 0.8 : -0.6}; });
  ProbeOptions options;
  options.samples = 96;
  options.scale = ProbeScale::D2;  // the spread over all of D2, as the oracle's scale tends to
  options.seed = 4;
  const ProbeResult result = probe_pseudo_actions(setup.store, *setup.simulator, setup.agent, options);
  ASSERT_EQ(result.candidates.count("oracle"), 1u);
  const double oracle_error = result.candidates.at("oracle").state_error;
  EXPECT_EQ(result.candidates.at("recorded").state_error, 0.0);
  for (const char* other : {"average", "hold", "random"}) {
    EXPECT_LT(oracle_error, result.candidates.at(other).state_error) << other;
  }
  // `best` is the same search under the probe's scale, which differs only slightly from the running
  // one the oracle labelled with: the two are all but equal.
  EXPECT_LE(oracle_error, 1.05 * result.candidates.at("best").state_error);
}

TEST(OracleRelabeler, ASacOracleRunLogsItsLabelsAndTheProbeReadsThem) {
  Config config = testing::state_cartpole_run("sac_oracle", 1, 800, 400);
  config.set_int("train.seed_agent_steps", 20);
  config.set_int("train.batch_size", 16);
  config.set_int("run.probe_samples", 16);
  config.set_int("agent.hidden_dim", 32);
  const auto dir = testing::fresh_run_dir("sac_oracle_run");
  execute_run(prepare_run(config), dir);
  const auto train = testing::read_csv(dir / "train.csv");
  const auto& header = train[0];
  const auto& last = train.back();
  for (const char* column : {"probe_oracle_state_error", "pseudo_action_distance", "extra_critic_loss"}) {
    const std::size_t at = testing::column_index(header, column);
    ASSERT_LT(at, header.size()) << column;
    EXPECT_NE(last[at], "nan") << column;
  }
  // The labelling phase is timed on its own.
  const auto timing = testing::read_csv(dir / "timing.csv");
  EXPECT_GT(std::stod(timing.back()[testing::column_index(timing[0], "label_s")]), 0.0);
}

TEST(AuxiliaryAverage, SacAvgAuxTrainsTheEncoderThroughTheIdmLossAndSacAvgDoesNot) {
  const std::map<std::string, std::string> small = {{"hidden_dim", "32"}, {"feature_dim", "16"}, {"idm_hidden_dim", "32"}};
  AgentContext context;
  context.kind = ObservationKind::States;
  context.channels = 5;
  context.action_dim = 1;
  Method aux = make_method("sac_avg_aux", context, small);
  Method plain = make_method("sac_avg", context, small);
  auto& aux_agent = dynamic_cast<SacAgent&>(*aux.agent);
  auto& plain_agent = dynamic_cast<SacAgent&>(*plain.agent);
  ASSERT_NE(aux_agent.inverse_dynamics(), nullptr);
  EXPECT_EQ(plain_agent.inverse_dynamics(), nullptr);
  EXPECT_TRUE(aux.relabeler->needs().skipped_frames);  // the average's labels, from D2

  // One IDM step: only the encoder (and the IDM) of sac_avg_aux move; sac_avg has none to take.
  TransitionBatch d1;
  d1.kind = ObservationKind::States;
  d1.batch_size = 8;
  d1.action_dim = 1;
  d1.channels = 5;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  for (int i = 0; i < 8 * 5; ++i) {
    d1.obs_states.push_back(unit(rng));
    d1.next_obs_states.push_back(unit(rng));
  }
  for (int i = 0; i < 8; ++i) {
    d1.actions.push_back(unit(rng));
    d1.rewards.push_back(0.5f);
    d1.not_done.push_back(1.0f);
    d1.env_steps.push_back(i);
  }
  const auto encoder_before = aux_agent.encoder().parameters();
  std::vector<torch::Tensor> copies;
  for (const auto& p : encoder_before) copies.push_back(p.detach().clone());
  const Metrics fitted = aux.relabeler->fit(d1);
  EXPECT_EQ(fitted.count("idm_loss"), 1u);
  bool moved = false;
  const auto after = aux_agent.encoder().parameters();
  for (std::size_t i = 0; i < after.size(); ++i) moved = moved || !torch::equal(after[i], copies[i]);
  EXPECT_TRUE(moved);
  EXPECT_TRUE(plain.relabeler->fit(d1).empty());
  // In a full update, too: sac_avg_aux's agent takes its IDM step, sac_avg's has none.
  EXPECT_EQ(aux.agent->update(d1, 1).count("idm_loss"), 1u);
  EXPECT_EQ(plain.agent->update(d1, 1).count("idm_loss"), 0u);
  EXPECT_EQ(aux_agent.idm_updates(), 2);
}

// The IDM relabeler, recording each batch fit() is given.
class RecordingIdm : public Relabeler {
 public:
  explicit RecordingIdm(std::unique_ptr<Relabeler> inner) : inner_(std::move(inner)) {}
  std::string name() const override { return inner_->name(); }
  RelabelerNeeds needs() const override { return inner_->needs(); }
  void bind(Agent& agent, const std::string& agent_name) override {
    set_agent(agent);
    inner_->bind(agent, agent_name);
  }
  Metrics fit(const TransitionBatch& canonical) override {
    fits.push_back(canonical.env_steps);
    return inner_->fit(canonical);
  }
  int extra_fits_per_update() const override { return inner_->extra_fits_per_update(); }
  void label(TransitionBatch& batch) override { inner_->label(batch); }
  Metrics update_critic_on_skipped(TransitionBatch& skipped) override { return inner_->update_critic_on_skipped(skipped); }
  std::vector<std::string> metric_names() const override { return inner_->metric_names(); }
  std::vector<std::vector<std::int64_t>> fits;

 private:
  std::unique_ptr<Relabeler> inner_;
};

TEST(IdmUpdates, ThreeIdmStepsPerAgentStepOnDistinctBatches) {
  Config config = testing::state_cartpole_run("sac_idm", 2, 800, 800);
  config.set_int("train.seed_agent_steps", 20);
  config.set_int("train.batch_size", 16);
  config.set_int("train.idm_pretrain_steps", 5);
  config.set_int("run.probe_samples", 0);
  config.set_int("agent.hidden_dim", 32);
  config.set_int("agent.idm_updates", 3);
  const PreparedRun run = prepare_run(config);
  const auto env = make_env("cartpole-swingup", EnvOptions{});
  Method method = build_method(run, env->spec());
  RecordingIdm relabeler(std::move(method.relabeler));
  relabeler.bind(*method.agent, "sac");
  EXPECT_EQ(relabeler.extra_fits_per_update(), 2);
  const auto dir = testing::fresh_run_dir("idm_updates");
  OffPolicyTrainer trainer(run.settings, *method.agent, relabeler, dir, trainer_options_for(run));
  const TrainingSummary summary = trainer.run();
  const std::int64_t training_steps = summary.agent_steps - 20;  // K = 8: 100 agent steps
  // The pre-training's 5, then per agent step one inside update() and two more.
  EXPECT_EQ(relabeler.fits.size(), static_cast<std::size_t>(5 + 2 * training_steps));
  EXPECT_EQ(dynamic_cast<SacAgent&>(*method.agent).idm_updates(), 5 + 3 * training_steps);
  // The two extra fits of an agent step draw fresh batches: never the same twice in a row.
  for (std::size_t i = 5; i + 1 < relabeler.fits.size(); i += 2) EXPECT_NE(relabeler.fits[i], relabeler.fits[i + 1]) << i;
}

TEST(ProbeD1View, TheRecordedActionScoresExactlyZero) {
  Config config = testing::state_cartpole_run("sac_idm", 1, 800, 400);
  config.set_int("train.seed_agent_steps", 20);
  config.set_int("train.batch_size", 16);
  config.set_int("run.probe_samples", 16);
  config.set_int("agent.hidden_dim", 32);
  const auto dir = testing::fresh_run_dir("probe_d1");
  execute_run(prepare_run(config), dir);
  const auto train = testing::read_csv(dir / "train.csv");
  const std::size_t recorded = testing::column_index(train[0], "probe_d1_recorded_state_error");
  const std::size_t idm = testing::column_index(train[0], "probe_d1_idm_state_error");
  ASSERT_LT(recorded, train[0].size());
  ASSERT_LT(idm, train[0].size());
  int probed = 0;
  for (std::size_t row = 1; row < train.size(); ++row) {
    if (train[row][recorded] == "nan") continue;
    ++probed;
    EXPECT_EQ(std::stod(train[row][recorded]), 0.0) << "row " << row;
    EXPECT_GT(std::stod(train[row][idm]), 0.0) << "row " << row;
  }
  EXPECT_GE(probed, 2);
}

}  // namespace
}  // namespace skipframe
