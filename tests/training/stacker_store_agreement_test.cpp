// What the agent acts on is what it later trains on: the stack ObservationStacker hands the agent
// at a decision step equals the stack the ReplayStore samples for that step (D1's obs), and the
// next decision's stack equals that transition's next_obs, pixels and states, across an episode
// boundary (frames before an episode's start repeat its first frame in both).
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "buffers/observation_stacker.h"
#include "buffers/replay_store.h"
#include "envs/action_repeat.h"
#include "envs/dmc_env.h"
#include "envs/random_actions.h"

namespace skipframe {
namespace {

void expect_stacks_agree(ObservationKind kind) {
  EnvOptions env_options;
  env_options.observation_kind = kind;
  env_options.image_height = env_options.image_width = 24;
  env_options.render_quality = RenderQuality::Fast;
  const auto env = make_env("cartpole-swingup", env_options);
  const int k = 8, frames = 3;
  ActionRepeat repeat(*env, k);
  ReplayOptions options = replay_options_for(env->spec(), k);
  options.frame_stack = frames;
  options.d1_capacity = 1000;
  options.d2_capacity = 7000;
  ReplayStore store(options);
  ObservationStacker stacker(env->spec(), frames);
  RandomState random(5);

  // The trainer's feeding sequence (core/trainer/off_policy_trainer.cpp, agent_step), over one
  // and a half episodes; the observation acted on at each decision, by its global env step.
  std::map<std::int64_t, Observation> acted_on;
  std::set<std::int64_t> last_decisions;  // decisions whose agent step ended their episode
  std::int64_t env_step = 0;
  env->seed(3);
  TimeStep first = repeat.reset();
  stacker.reset(first);
  store.begin_episode(first);
  int episodes = 0;
  while (episodes < 2 && env_step < 1500) {
    acted_on[env_step] = stacker.observation();
    std::vector<double> action = uniform_random_action(env->spec(), random);
    for (double& value : action) value = static_cast<double>(static_cast<float>(value));
    const AgentStep step = repeat.step(action, FrameRendering::All);
    store.add_agent_step(step);
    env_step += static_cast<std::int64_t>(step.frames.size());
    if (!step.last) {
      stacker.push(step.final_frame());
    } else {
      last_decisions.insert(env_step - static_cast<std::int64_t>(step.frames.size()));
      ++episodes;
      first = repeat.reset();
      stacker.reset(first);
      store.begin_episode(first);
    }
  }
  ASSERT_GE(episodes, 1);  // the boundary was crossed

  std::vector<std::int64_t> positions(static_cast<std::size_t>(store.d1_size()));
  for (std::size_t i = 0; i < positions.size(); ++i) positions[i] = static_cast<std::int64_t>(i);
  TransitionBatch batch;
  store.gather(ReplayView::D1, positions, batch);
  const std::size_t row = kind == ObservationKind::Pixels ? static_cast<std::size_t>(batch.channels) * batch.height * batch.width
                                                          : static_cast<std::size_t>(batch.channels);
  int compared_next = 0;
  for (int i = 0; i < batch.batch_size; ++i) {
    const std::int64_t t = batch.env_steps[i];
    ASSERT_EQ(acted_on.count(t), 1u) << "no decision at env step " << t;
    const Observation& obs = acted_on.at(t);
    if (kind == ObservationKind::Pixels) {
      const std::vector<std::uint8_t> sampled(batch.obs_pixels.begin() + i * row, batch.obs_pixels.begin() + (i + 1) * row);
      EXPECT_EQ(sampled, obs.pixels) << "obs at env step " << t;
    } else {
      const std::vector<float> sampled(batch.obs_states.begin() + i * row, batch.obs_states.begin() + (i + 1) * row);
      EXPECT_EQ(sampled, obs.states) << "obs at env step " << t;
    }
    // The next decision of the same episode acted on this transition's next_obs.
    const auto next = acted_on.find(t + k);
    if (next == acted_on.end() || last_decisions.count(t) > 0) continue;
    ++compared_next;
    if (kind == ObservationKind::Pixels) {
      const std::vector<std::uint8_t> sampled(batch.next_obs_pixels.begin() + i * row,
                                              batch.next_obs_pixels.begin() + (i + 1) * row);
      EXPECT_EQ(sampled, next->second.pixels) << "next_obs at env step " << t;
    } else {
      const std::vector<float> sampled(batch.next_obs_states.begin() + i * row, batch.next_obs_states.begin() + (i + 1) * row);
      EXPECT_EQ(sampled, next->second.states) << "next_obs at env step " << t;
    }
  }
  EXPECT_GT(compared_next, batch.batch_size / 2);
}

TEST(StackerAndStore, PixelStacksAgreeAcrossAnEpisodeBoundary) { expect_stacks_agree(ObservationKind::Pixels); }

TEST(StackerAndStore, StateStacksAgreeAcrossAnEpisodeBoundary) { expect_stacks_agree(ObservationKind::States); }

}  // namespace
}  // namespace skipframe
