// The pseudo-action probe: the recorded action sequence reproduces the stored end state, a held
// constant action reproduces its own rollout exactly, a random action misses by more than the
// window average, and the trainer logs the probe at its evaluations.
#include <gtest/gtest.h>

#include "tests/null_agent.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <string>

#include "agents/api/inverse_dynamics_agent.h"
#include "buffers/replay_store.h"
#include "core/util/errors.h"
#include "core/trainer/pseudo_action_probe.h"
#include "core/util/random_state.h"
#include "core/trainer/trainer_settings.h"
#include "envs/action_repeat.h"
#include "envs/dmc_env.h"
#include "envs/random_actions.h"
#include "experiments/run/training_run.h"
#include "tests/training/run_fixtures.h"

namespace skipframe {
namespace {

using testing::fresh_run_dir;
using testing::read_csv;

// An agent without a model: the probe then compares the model-free candidates only.
using ModelFreeAgent = testing::NullAgent;

ReplayOptions probe_store_options(const EnvSpec& spec, int k) {
  ReplayOptions options = replay_options_for(spec, k);
  options.frame_stack = spec.observation_kind == ObservationKind::Pixels ? 3 : 1;
  options.physics_state_dim = spec.physics_state_dim;
  options.d1_capacity = 10000;
  options.d2_capacity = 10000;
  return options;
}

// Fills `store` with `episodes` episodes of `env`, choosing each agent step's action with `policy`.
template <typename Policy>
void fill(ReplayStore& store, DmcEnv& env, int k, int episodes, Policy policy) {
  ActionRepeat repeat(env, k);
  for (int e = 0; e < episodes; ++e) {
    store.begin_episode(e == 0 ? repeat.reset(7) : repeat.reset());
    AgentStep step;
    do {
      step = repeat.step(policy());
      store.add_agent_step(step);
    } while (!step.last);
  }
}

// `fill` with actions drawn uniformly in cartpole's [-1, 1] from a generator seeded `seed`.
void fill_uniform(ReplayStore& store, DmcEnv& env, int k, int episodes, std::uint64_t seed) {
  std::mt19937_64 generator(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  fill(store, env, k, episodes, [&] { return std::vector<double>{uniform(generator)}; });
}

// Two episodes of cartpole, each holding one action throughout (0.5, then -0.25: exactly
// representable in float32, as the store keeps actions).
void fill_one_action_per_episode(ReplayStore& store, DmcEnv& env, int k) {
  const std::vector<double> constants = {0.5, -0.25};
  std::size_t episode = 0;
  int steps_in_episode = 0;
  const int agent_steps_per_episode = (env.spec().episode_steps + k - 1) / k;
  fill(store, env, k, 2, [&] {
    if (steps_in_episode == agent_steps_per_episode) {
      steps_in_episode = 0;
      ++episode;
    }
    ++steps_in_episode;
    return std::vector<double>{constants[episode]};
  });
}

TEST(PseudoActionProbe, ConstantActionReproducesItsOwnRolloutExactly) {
  auto env = make_env("cheetah-run", EnvOptions{});
  env->reset(3);
  const std::vector<double> constant = {0.25, -0.5, 0.75, -1.0, 0.0, 0.5};
  for (int i = 0; i < 20; ++i) env->step(constant);  // somewhere inside an episode
  const std::vector<double> start = env->step(constant).physics;
  std::vector<double> recorded;
  for (int i = 0; i < 4; ++i) recorded = env->step(constant).physics;

  env->restore_physics(start);
  for (int i = 0; i < 4; ++i) env->step_physics(constant);
  std::vector<double> replayed;
  env->physics().flat_state(replayed);
  ASSERT_EQ(replayed.size(), recorded.size());
  for (std::size_t d = 0; d < recorded.size(); ++d) EXPECT_EQ(replayed[d], recorded[d]) << "coordinate " << d;
}

TEST(PseudoActionProbe, HeldActionsGiveZeroErrorForRecordedHoldAndAverage) {
  auto env = make_env("cartpole-swingup", EnvOptions{});
  const int k = 4;
  ReplayStore store(probe_store_options(env->spec(), k));
  // Every window's two actions are equal, so the recorded sequence, the held action and the
  // window average are all the same action.
  fill_one_action_per_episode(store, *env, k);
  ModelFreeAgent agent;
  ProbeOptions options;
  options.samples = 200;
  const ProbeResult result = probe_pseudo_actions(store, *env, agent, options);
  EXPECT_EQ(result.samples, 200);
  EXPECT_EQ(result.action_repeat, k);
  EXPECT_EQ(result.candidates.count("idm"), 0u);
  EXPECT_TRUE(result.transfer.empty()) << "no label is scored on both D1 and D2 without an IDM";
  EXPECT_EQ(result.candidates.at("recorded").state_error, 0.0);
  EXPECT_EQ(result.candidates.at("hold").state_error, 0.0);
  EXPECT_LT(result.candidates.at("average").state_error, 1e-9);  // w a + (1 - w) a rounds
  EXPECT_GT(result.candidates.at("random").state_error, 1e-3);
  EXPECT_FALSE(result.candidates.at("recorded").pixel_error.has_value());  // a state run renders nothing
}

TEST(PseudoActionProbe, RecordedIsZeroAndRandomMissesByMoreThanTheAverage) {
  auto env = make_env("cartpole-swingup", EnvOptions{});
  const int k = 8;
  ReplayStore store(probe_store_options(env->spec(), k));
  // Smoothly varying actions (a slow random walk), as a trained policy's are: the window average
  // is then a good guess, and a random action is not.
  std::mt19937_64 generator(11);
  std::normal_distribution<double> step_size(0.0, 0.2);
  double action = 0.0;
  fill(store, *env, k, 2, [&] {
    action = std::clamp(action + step_size(generator), -1.0, 1.0);
    return std::vector<double>{action};
  });
  ModelFreeAgent agent;
  ProbeOptions options;
  options.samples = 300;
  options.seed = 5;
  const ProbeResult result = probe_pseudo_actions(store, *env, agent, options);
  // The stored actions are float32 copies of the double actions applied: round-off only.
  EXPECT_LT(result.candidates.at("recorded").state_error, 1e-5);
  const double average = result.candidates.at("average").state_error;
  const double hold = result.candidates.at("hold").state_error;
  const double random = result.candidates.at("random").state_error;
  EXPECT_GT(average, 1e-6);
  EXPECT_GT(random, 2.0 * average);
  EXPECT_GT(random, hold);
  // The searched best constant action starts from the average and keeps only improvements; with
  // the action changing inside most windows, no constant reproduces them exactly.
  const double best = result.candidates.at("best").state_error;
  EXPECT_LE(best, average);
  EXPECT_GT(best, 1e-6);

  // The same seed draws the same samples: the probe is a pure function of the store and seed.
  const ProbeResult again = probe_pseudo_actions(store, *env, agent, options);
  EXPECT_EQ(again.candidates.at("random").state_error, random);
}

TEST(PseudoActionProbe, MedianAndWorstSampleComeFromTheOldestTransitionsAsked) {
  auto env = make_env("cartpole-swingup", EnvOptions{});
  const int k = 8;
  ReplayStore store(probe_store_options(env->spec(), k));
  fill_uniform(store, *env, k, 2, 3);
  ModelFreeAgent agent;
  ProbeOptions options;
  options.samples = 40;
  options.seed = 9;
  options.d2_oldest = 100;  // of the 2 x 124 x 7 = 1,736 held
  ASSERT_GT(store.d2_size(), 1000);
  const ProbeResult result = probe_pseudo_actions(store, *env, agent, options);
  for (const char* name : {"average", "best", "hold", "random"}) {
    const CandidateError& error = result.candidates.at(name);
    const WorstSample& worst = error.worst;
    EXPECT_LT(worst.d2_position, 100) << name;
    EXPECT_GE(worst.state_error, error.state_error) << name;  // the largest sample is no smaller than the mean
    EXPECT_GE(worst.state_error, error.median_state_error) << name;
    EXPECT_GT(error.median_state_error, 0.0) << name;
    EXPECT_GE(worst.offset, 1) << name;
    EXPECT_LE(worst.offset, k - 1) << name;
    // The oldest 100 of the first episode's 124 x 7: its first 15 windows, env steps 1 to 121.
    EXPECT_GE(worst.env_step, 1) << name;
    EXPECT_LE(worst.env_step, 121) << name;
    EXPECT_TRUE(worst.coordinate.rfind("qpos ", 0) == 0 || worst.coordinate.rfind("qvel ", 0) == 0)
        << worst.coordinate;
    EXPECT_GT(worst.scale, 0.0) << name;
    EXPECT_NE(worst.deviation, 0.0) << name;
  }
  // Cartpole's coordinates are named after its joints: the slider and the hinge.
  std::set<std::string> named;
  for (const auto& entry : result.candidates) named.insert(entry.second.worst.coordinate.substr(5));
  for (const std::string& joint : named) EXPECT_TRUE(joint == "slider" || joint == "hinge_1") << joint;

  options.d2_oldest = store.d2_size() + 1;
  EXPECT_THROW(probe_pseudo_actions(store, *env, agent, options), UsageError);
  options.d2_oldest = -1;
  EXPECT_THROW(probe_pseudo_actions(store, *env, agent, options), UsageError);
}

// The best constant's search is most of a probe's replays; leaving it out must not move anything
// else, or a run that skips it would log numbers not comparable with one that does not.
TEST(PseudoActionProbe, LeavingOutTheBestSearchChangesNoOtherCandidate) {
  auto env = make_env("cartpole-swingup", EnvOptions{});
  const int k = 8;
  ReplayStore store(probe_store_options(env->spec(), k));
  fill_uniform(store, *env, k, 1, 21);
  ModelFreeAgent agent;
  ProbeOptions options;
  options.samples = 30;
  options.seed = 4;
  const ProbeResult with_best = probe_pseudo_actions(store, *env, agent, options);
  options.include_best = false;
  const ProbeResult without = probe_pseudo_actions(store, *env, agent, options);
  ASSERT_EQ(with_best.candidates.count("best"), 1u);
  EXPECT_EQ(without.candidates.count("best"), 0u);
  EXPECT_EQ(without.candidates.size(), with_best.candidates.size() - 1);
  for (const auto& entry : without.candidates) {
    const CandidateError& other = with_best.candidates.at(entry.first);
    EXPECT_EQ(entry.second.state_error, other.state_error) << entry.first;
    EXPECT_EQ(entry.second.median_state_error, other.median_state_error) << entry.first;
    EXPECT_EQ(entry.second.worst.env_step, other.worst.env_step) << entry.first;
    EXPECT_EQ(entry.second.worst.coordinate, other.worst.coordinate) << entry.first;
  }
  EXPECT_GT(without.candidates.at("random").state_error, 0.0);  // there was something to compare
  EXPECT_TRUE(probe_json(without)["candidates"]["best"].is_null());
}

// An agent whose policy holds one action everywhere; it keeps every observation it is asked about.
class ConstantPolicyAgent : public testing::NullAgent {
 public:
  explicit ConstantPolicyAgent(double action) : action_(action) {}
  std::vector<double> act(const Observation& observation, ActMode mode) override {
    asked.push_back(observation.states);
    modes.push_back(mode);
    return {action_};
  }
  std::vector<std::vector<float>> asked;
  std::vector<ActMode> modes;

 private:
  double action_;
};

// Every window holds 0.5, the policy says 0.25: each one-action candidate but random lies 0.25
// from the policy, on D2 and on D1; the policy is asked its mean action at each sample's start
// observation, once a sample and view; and nothing else moves when the distance is not asked for.
TEST(PseudoActionProbe, PolicyDistanceIsTheCandidatesDistanceFromThePolicysMeanAction) {
  auto env = make_env("cartpole-swingup", EnvOptions{});
  const int k = 4;
  ReplayStore store(probe_store_options(env->spec(), k));
  fill(store, *env, k, 1, [] { return std::vector<double>{0.5}; });
  ConstantPolicyAgent agent(0.25);
  ProbeOptions options;
  options.samples = 40;
  options.seed = 6;
  const ProbeResult result = probe_pseudo_actions(store, *env, agent, options);
  for (const char* name : {"recorded", "hold", "average"}) {  // the recorded sequence holds 0.5 here too
    ASSERT_TRUE(result.candidates.at(name).policy_distance.has_value()) << name;
    EXPECT_NEAR(*result.candidates.at(name).policy_distance, 0.25, 1e-7) << name;  // the average rounds
  }
  ASSERT_TRUE(result.d1_candidates.at("recorded").policy_distance.has_value());
  EXPECT_EQ(*result.d1_candidates.at("recorded").policy_distance, 0.25);
  // best starts from the average, already exact here, and keeps only what gains on it.
  ASSERT_TRUE(result.candidates.at("best").policy_distance.has_value());
  EXPECT_NEAR(*result.candidates.at("best").policy_distance, 0.25, 1e-6);
  ASSERT_TRUE(result.candidates.at("random").policy_distance.has_value());
  // Asked once a sample in each view, for its mean action, with a whole observation.
  ASSERT_EQ(agent.asked.size(), 2u * options.samples);
  for (const ActMode mode : agent.modes) EXPECT_EQ(mode, ActMode::Mean);
  for (const auto& observation : agent.asked) EXPECT_EQ(observation.size(), static_cast<std::size_t>(env->spec().state_dim));
  EXPECT_EQ(probe_json(result)["candidates"]["hold"]["policy_distance"].get<double>(),
            *result.candidates.at("hold").policy_distance);

  options.include_policy_distance = false;
  ConstantPolicyAgent unasked(0.25);
  const ProbeResult without = probe_pseudo_actions(store, *env, unasked, options);
  EXPECT_TRUE(unasked.asked.empty());
  // Every other number the same, in both views: the policy draws nothing from the probe's generator.
  nlohmann::json with_json = probe_json(result), without_json = probe_json(without);
  for (const char* view : {"candidates", "d1"}) {
    for (auto& [name, entry] : with_json[view].items()) {
      if (entry.is_null()) continue;
      EXPECT_TRUE(without_json[view][name]["policy_distance"].is_null()) << view << " " << name;
      entry.erase("policy_distance");
      without_json[view][name].erase("policy_distance");
    }
  }
  EXPECT_EQ(with_json, without_json);
}

// A policy that is a function of the observation, which also chose the actions recorded: on D1 the
// recorded action is then the policy's own at the window's start, so its distance is 0 to float32
// rounding; it would not be if the probe asked about another observation (the end's, a neighbour).
class ObservationPolicyAgent : public testing::NullAgent {
 public:
  static double policy(const std::vector<float>& observation) {
    // Cart position and velocity, which the cart's own pushes keep changing: never saturated.
    return 0.9 * std::sin(200.0 * observation[0] + 50.0 * observation[3]);
  }
  std::vector<double> act(const Observation& observation, ActMode) override { return {policy(observation.states)}; }
};

TEST(PseudoActionProbe, PolicyDistanceAsksThePolicyAtEachSamplesOwnStart) {
  auto env = make_env("cartpole-swingup", EnvOptions{});
  const int k = 4;
  ReplayStore store(probe_store_options(env->spec(), k));
  ActionRepeat repeat(*env, k);
  TimeStep frame = repeat.reset(9);
  store.begin_episode(frame);
  AgentStep step;
  do {
    // The store keeps observations and actions as float32: the policy sees what the probe will.
    const std::vector<float> observation(frame.state.begin(), frame.state.end());
    step = repeat.step({static_cast<double>(static_cast<float>(ObservationPolicyAgent::policy(observation)))});
    store.add_agent_step(step);
    frame = step.final_frame();
  } while (!step.last);
  ObservationPolicyAgent agent;
  ProbeOptions options;
  options.samples = 64;
  options.include_best = false;
  const ProbeResult result = probe_pseudo_actions(store, *env, agent, options);
  ASSERT_TRUE(result.d1_candidates.at("recorded").policy_distance.has_value());
  EXPECT_LT(*result.d1_candidates.at("recorded").policy_distance, 1e-7);
  // On D2 the window's a_t was chosen at o_t, l steps before the sample's start o_u.
  ASSERT_TRUE(result.candidates.at("hold").policy_distance.has_value());
  EXPECT_GT(*result.candidates.at("hold").policy_distance, 1e-2);
}

// Where the window switches action, the recorded sequence is no one action: no policy distance.
TEST(PseudoActionProbe, RecordedSwitchingSequenceHasNoPolicyDistance) {
  auto env = make_env("cartpole-swingup", EnvOptions{});
  const int k = 8;
  ReplayStore store(probe_store_options(env->spec(), k));
  fill_uniform(store, *env, k, 1, 21);
  ConstantPolicyAgent agent(0.0);
  ProbeOptions options;
  options.samples = 30;
  const ProbeResult result = probe_pseudo_actions(store, *env, agent, options);
  EXPECT_FALSE(result.candidates.at("recorded").policy_distance.has_value());
  ASSERT_TRUE(result.candidates.at("hold").policy_distance.has_value());
  EXPECT_TRUE(probe_json(result)["candidates"]["recorded"]["policy_distance"].is_null());
  // hold is a_t, drawn uniformly in [-1, 1]: a policy of 0 lies |a_t| from it, 0.5 on average.
  EXPECT_GT(*result.candidates.at("hold").policy_distance, 0.2);
  EXPECT_LT(*result.candidates.at("hold").policy_distance, 0.8);
}

// One probed sample leaves every coordinate's spread over the samples at zero, so the samples
// scale falls to its floor and any miss counts millions of scales; the d2 scale is each
// coordinate's spread over every transition drawn from, and recorded stays exact under either.
TEST(PseudoActionProbe, D2ScaleIsTheSpreadOverEveryTransitionDrawnFrom) {
  auto env = make_env("cartpole-swingup", EnvOptions{});
  const int k = 8;
  ReplayStore store(probe_store_options(env->spec(), k));
  fill_uniform(store, *env, k, 1, 31);
  ModelFreeAgent agent;
  ProbeOptions options;
  options.samples = 1;
  options.seed = 6;
  options.d2_oldest = 200;
  options.include_best = false;
  const ProbeResult by_samples = probe_pseudo_actions(store, *env, agent, options);
  options.scale = ProbeScale::D2;
  const ProbeResult by_d2 = probe_pseudo_actions(store, *env, agent, options);
  EXPECT_EQ(by_samples.scale, ProbeScale::Samples);
  EXPECT_EQ(by_d2.scale, ProbeScale::D2);
  EXPECT_EQ(probe_json(by_d2)["scale"], "d2");
  EXPECT_EQ(probe_json(by_samples)["scale"], "samples");

  // The spread of each of cartpole's coordinates (qpos slider, hinge_1; qvel slider, hinge_1)
  // over the recorded end states of the 200 oldest D2 transitions, worked out here independently.
  const std::vector<std::string> coordinates = {"qpos slider", "qpos hinge_1", "qvel slider", "qvel hinge_1"};
  std::vector<double> spread(coordinates.size());
  for (std::size_t d = 0; d < coordinates.size(); ++d) {
    std::vector<double> values;
    for (std::int64_t j = 0; j < 200; ++j) {
      values.push_back(store.physics_state(store.newest_frame_ids(ReplayView::D2, j).second)[1 + d]);
    }
    double mean = 0.0, squares = 0.0;
    for (double v : values) mean += v / values.size();
    for (double v : values) squares += (v - mean) * (v - mean) / values.size();
    spread[d] = std::sqrt(squares);
    ASSERT_GT(spread[d], 1e-3) << coordinates[d];
  }
  for (const char* name : {"average", "hold", "random"}) {
    const WorstSample& samples_worst = by_samples.candidates.at(name).worst;
    const WorstSample& d2_worst = by_d2.candidates.at(name).worst;
    EXPECT_EQ(samples_worst.scale, 1e-6) << name;  // one sample: no spread, the floor
    // The same sample and the same reached state, only scaled differently.
    EXPECT_EQ(d2_worst.env_step, samples_worst.env_step) << name;
    const auto at = std::find(coordinates.begin(), coordinates.end(), d2_worst.coordinate);
    ASSERT_NE(at, coordinates.end()) << d2_worst.coordinate;
    EXPECT_NEAR(d2_worst.scale, spread[at - coordinates.begin()], 1e-12 * spread[at - coordinates.begin()]) << name;
    // The root mean square over 4 coordinates of which this one is the largest term.
    const double largest = std::abs(d2_worst.deviation) / d2_worst.scale;
    const double error = by_d2.candidates.at(name).state_error;
    EXPECT_LE(error, largest * (1 + 1e-12)) << name;
    EXPECT_GE(error, largest / 2 * (1 - 1e-12)) << name;
    EXPECT_GT(by_samples.candidates.at(name).state_error, 1000.0 * error) << name;
  }
  EXPECT_LT(by_d2.candidates.at("recorded").state_error, 1e-5);

  EXPECT_EQ(parse_probe_scale("d2", "x"), ProbeScale::D2);
  try {
    parse_probe_scale("median", "run.probe_scale");
    ADD_FAILURE() << "accepted";
  } catch (const UsageError& e) {
    const std::string text = e.what();
    EXPECT_NE(text.find("run.probe_scale"), std::string::npos) << text;
    EXPECT_NE(text.find("median"), std::string::npos) << text;
    EXPECT_NE(text.find("\"samples\""), std::string::npos) << text;
  }
}

// An IDM that needs no training: on a window batch it answers the window's first action a_t, on a
// D1 batch the recorded action, so its right and wrong answers are known. It keeps every batch
// it is asked to label.
class FirstActionIdmAgent : public testing::NullAgent, public InverseDynamicsAgent {
 public:
  bool has_inverse_dynamics() const override { return true; }
  int idm_steps_per_update() const override { return 1; }
  Metrics fit_inverse_dynamics(const TransitionBatch&) override { return {}; }
  void infer_pseudo_actions(TransitionBatch& batch) override {
    labelled.push_back(batch);
    if (!batch.window_first_actions.empty()) batch.actions = batch.window_first_actions;
  }
  Metrics update_critic_with_inferred_actions(TransitionBatch&) override { return {}; }
  std::vector<TransitionBatch> labelled;
};

// The batches of D2 windows the IDM labelled: the D2 view's, then the held windows'.
std::vector<const TransitionBatch*> window_batches(const FirstActionIdmAgent& agent) {
  std::vector<const TransitionBatch*> batches;
  for (const TransitionBatch& batch : agent.labelled) {
    if (!batch.window_first_actions.empty()) batches.push_back(&batch);
  }
  return batches;
}

// The held windows hold each D2 window's first action from its start: a label that answers that
// action is exact there (0, in states and actions), exact on D1 too, and short of best on D2, whose
// windows switch action. The IDM sees the held end state's observation, not the recorded one.
TEST(PseudoActionProbe, HeldWindowsScoreTheHeldActionAtZeroFromTheirOwnEndState) {
  auto env = make_env("cartpole-swingup", EnvOptions{});
  const int k = 8;
  ReplayStore store(probe_store_options(env->spec(), k));
  std::mt19937_64 generator(11);
  std::normal_distribution<double> step_size(0.0, 0.3);
  double action = 0.0;
  fill(store, *env, k, 2, [&] {
    // float32 values, as the trainer applies: the recorded actions then replay exactly.
    action = static_cast<float>(std::clamp(action + step_size(generator), -1.0, 1.0));
    return std::vector<double>{action};
  });
  FirstActionIdmAgent agent;
  ProbeOptions options;
  options.samples = 200;
  options.seed = 3;
  const ProbeResult result = probe_pseudo_actions(store, *env, agent, options);
  ASSERT_EQ(result.transfer.count("idm"), 1u);
  const LabelTransfer& idm = result.transfer.at("idm");
  ASSERT_TRUE(idm.held_state_error.has_value());
  ASSERT_TRUE(idm.held_action_error.has_value());
  EXPECT_EQ(*idm.held_state_error, 0.0);
  EXPECT_EQ(*idm.held_action_error, 0.0);
  EXPECT_EQ(idm.d1_state_error, 0.0);
  EXPECT_EQ(idm.d1_action_error, 0.0);
  EXPECT_GT(idm.d2_state_from_best, 1e-4);  // a_t is not the best constant of a switching window
  // On D2 the label is a_t, the hold candidate's action.
  EXPECT_EQ(result.candidates.at("idm").state_error, result.candidates.at("hold").state_error);
  const std::vector<const TransitionBatch*> windows = window_batches(agent);
  ASSERT_EQ(windows.size(), 2u);
  EXPECT_EQ(windows[1]->obs_states, windows[0]->obs_states);            // the same starts
  EXPECT_NE(windows[1]->next_obs_states, windows[0]->next_obs_states);  // other ends
  // and one action throughout
  EXPECT_EQ(windows[1]->window_second_actions, windows[0]->window_first_actions);
  for (float weight : windows[1]->window_first_weights) EXPECT_EQ(weight, 1.0f);

  // Without the transfer, no held windows are labelled; the candidates are unchanged.
  FirstActionIdmAgent quiet;
  ProbeOptions without = options;
  without.include_transfer = false;
  const ProbeResult plain = probe_pseudo_actions(store, *env, quiet, without);
  EXPECT_TRUE(plain.transfer.empty());
  EXPECT_EQ(window_batches(quiet).size(), 1u);
  EXPECT_EQ(plain.candidates.at("idm").state_error, result.candidates.at("idm").state_error);
  EXPECT_EQ(plain.d1_candidates.at("idm").state_error, result.d1_candidates.at("idm").state_error);

  // A store completed with other model values: rewards and held windows are left out.
  FirstActionIdmAgent unstored;
  ProbeOptions completed = options;
  completed.episode_model_stored = false;
  const ProbeResult older = probe_pseudo_actions(store, *env, unstored, completed);
  EXPECT_FALSE(older.transfer.at("idm").held_state_error.has_value());
  EXPECT_FALSE(older.transfer.at("idm").held_action_error.has_value());
  EXPECT_TRUE(std::isnan(older.candidates.at("recorded").reward_error));
  EXPECT_TRUE(std::isnan(older.d1_candidates.at("recorded").reward_error));
  EXPECT_EQ(older.candidates.at("best").state_error, result.candidates.at("best").state_error);
}

// Where each window holds one action, the held window is the recorded one: the observation the
// probe computes for its end is the one the env recorded, to the bit.
TEST(PseudoActionProbe, HeldWindowOfAConstantWindowEndsInTheRecordedObservation) {
  auto env = make_env("cartpole-swingup", EnvOptions{});
  const int k = 4;
  ReplayStore store(probe_store_options(env->spec(), k));
  fill_one_action_per_episode(store, *env, k);
  FirstActionIdmAgent agent;
  ProbeOptions options;
  options.samples = 100;
  const ProbeResult result = probe_pseudo_actions(store, *env, agent, options);
  const std::vector<const TransitionBatch*> windows = window_batches(agent);
  ASSERT_EQ(windows.size(), 2u);
  EXPECT_EQ(windows[1]->next_obs_states, windows[0]->next_obs_states);
  EXPECT_EQ(windows[1]->rewards, windows[0]->rewards);  // the held window's own rewards, replayed
  EXPECT_EQ(*result.transfer.at("idm").held_state_error, 0.0);
}

TEST(PseudoActionProbe, PixelErrorIsZeroForTheRecordedSequence) {
  EnvOptions env_options;
  env_options.observation_kind = ObservationKind::Pixels;
  env_options.image_height = env_options.image_width = 32;
  auto env = make_env("cartpole-swingup", env_options);
  const int k = 8;
  ReplayStore store(probe_store_options(env->spec(), k));
  RandomState random(4);
  int steps = 0;
  ActionRepeat repeat(*env, k);
  store.begin_episode(repeat.reset(2));
  for (; steps < 20; ++steps) store.add_agent_step(repeat.step(uniform_random_action(env->spec(), random)));
  ModelFreeAgent agent;
  ProbeOptions options;
  options.samples = 16;
  options.pixel_samples = 8;
  const ProbeResult result = probe_pseudo_actions(store, *env, agent, options);
  EXPECT_EQ(result.pixel_samples, 8);
  ASSERT_TRUE(result.candidates.at("recorded").pixel_error.has_value());
  EXPECT_LT(*result.candidates.at("recorded").pixel_error, 1e-3);
  EXPECT_GT(*result.candidates.at("random").pixel_error, *result.candidates.at("recorded").pixel_error);
}

TEST(PseudoActionProbe, StoresWithoutSkippedFramesOrPhysicsAreRefusedWithTheReason) {
  auto env = make_env("cartpole-swingup", EnvOptions{});
  ReplayOptions decisions = probe_store_options(env->spec(), 4);
  decisions.store_skipped_frames = false;
  ReplayStore decision_store(decisions);
  EXPECT_NE(probe_unavailable_reason(decision_store).find("decision frames only"), std::string::npos);
  ReplayOptions no_physics = probe_store_options(env->spec(), 4);
  no_physics.physics_state_dim = 0;
  ReplayStore physics_free(no_physics);
  EXPECT_NE(probe_unavailable_reason(physics_free).find("buffer.physics"), std::string::npos);
  ReplayStore empty(probe_store_options(env->spec(), 4));
  EXPECT_NE(probe_unavailable_reason(empty).find("no transitions"), std::string::npos);
  ModelFreeAgent agent;
  EXPECT_THROW(probe_pseudo_actions(empty, *env, agent, ProbeOptions{}), UsageError);
}

TEST(PseudoActionProbe, TrainerLogsTheProbeAtEachEvaluation) {
  Config config = testing::state_cartpole_run("sac_idm", 1, 800, 400);
  config.set_int("run.log_every", 200);
  config.set_int("run.probe_samples", 64);
  config.set_int("train.seed_agent_steps", 16);
  config.set_int("train.batch_size", 8);
  config.set_int("agent.hidden_dim", 32);
  config.set_int("agent.idm_hidden_dim", 32);
  const auto dir = fresh_run_dir("probe_logged");
  execute_run(prepare_run(config), dir);
  const auto train = read_csv(dir / "train.csv");
  const auto& header = train[0];
  const auto column = [&header](const std::string& name) {
    const std::size_t index = testing::column_index(header, name);
    EXPECT_LT(index, header.size()) << name;
    return index;
  };
  int probed_rows = 0;
  for (std::size_t row = 1; row < train.size(); ++row) {
    const std::string& step = train[row][column("env_step")];
    const bool eval_row = step == "400" || step == "800";
    EXPECT_EQ(train[row][column("probe_env_step")] != "nan", eval_row) << "env step " << step;
    if (!eval_row) continue;
    ++probed_rows;
    EXPECT_EQ(train[row][column("probe_env_step")], step);
    // The trainer applies the float32 action the store keeps: the recorded sequence is exact.
    EXPECT_EQ(std::stod(train[row][column("probe_recorded_state_error")]), 0.0);
    EXPECT_GT(std::stod(train[row][column("probe_idm_state_error")]), 0.0);
    EXPECT_GT(std::stod(train[row][column("probe_random_state_error")]), 0.0);
    EXPECT_LE(std::stod(train[row][column("probe_best_state_error")]),
              std::stod(train[row][column("probe_average_state_error")]));
    EXPECT_EQ(train[row][column("probe_random_pixel_error")], "nan");  // states: nothing rendered
  }
  EXPECT_EQ(probed_rows, 2);
}

TEST(PseudoActionProbe, TrainerLeavesTheBestColumnsNanWhenTheSearchIsOff) {
  Config config = testing::state_cartpole_run("sac_avg", 1, 400, 400);
  config.set_int("run.probe_samples", 32);
  config.set_bool("run.probe_best", false);
  config.set_int("train.seed_agent_steps", 16);
  config.set_int("train.batch_size", 8);
  config.set_int("agent.hidden_dim", 32);
  const auto dir = fresh_run_dir("probe_without_best");
  execute_run(prepare_run(config), dir);
  const auto train = read_csv(dir / "train.csv");
  const std::size_t step = testing::column_index(train[0], "env_step");
  const std::size_t best = testing::column_index(train[0], "probe_best_state_error");
  const std::size_t average = testing::column_index(train[0], "probe_average_state_error");
  ASSERT_LT(best, train[0].size());
  ASSERT_LT(average, train[0].size());
  int probed_rows = 0;
  for (std::size_t row = 1; row < train.size(); ++row) {
    if (train[row][step] != "400") continue;
    ++probed_rows;
    EXPECT_EQ(train[row][best], "nan");
    EXPECT_GT(std::stod(train[row][average]), 0.0);  // the probe itself still ran
  }
  EXPECT_EQ(probed_rows, 1);
  // config.toml keeps the choice, so a resumed run goes on without the search too.
  EXPECT_FALSE(trainer_settings_from(Config::load_file(dir / "config.toml")).probe_best);
}

// reach-duplo's free brick (a quaternion MuJoCo normalises in place) on contact-rich steps, and
// the seed phase's random actions: the stored transitions still replay exactly.
TEST(PseudoActionProbe, RecordedSequenceIsExactOnReachDuplo) {
  Config config = testing::state_cartpole_run("sac_avg", 1, 1000, 1000);
  config.set_string("run.task", "reach-duplo");
  config.set_int("run.probe_samples", 48);
  config.set_int("train.seed_agent_steps", 250);
  config.set_int("train.batch_size", 8);
  config.set_int("agent.hidden_dim", 32);
  const auto dir = fresh_run_dir("probe_reach_duplo");
  execute_run(prepare_run(config), dir);
  const auto train = read_csv(dir / "train.csv");
  const std::size_t recorded = testing::column_index(train[0], "probe_recorded_state_error");
  const std::size_t average = testing::column_index(train[0], "probe_average_state_error");
  ASSERT_LT(recorded, train[0].size());
  int probed_rows = 0;
  for (std::size_t row = 1; row < train.size(); ++row) {
    if (train[row][recorded] == "nan") continue;
    ++probed_rows;
    EXPECT_EQ(std::stod(train[row][recorded]), 0.0);
    EXPECT_GT(std::stod(train[row][average]), 0.0);  // the probe did replay something else
  }
  EXPECT_EQ(probed_rows, 1);
}

}  // namespace
}  // namespace skipframe
