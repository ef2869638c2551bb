// ball_in_cup-catch against dm_control 1.0.7 (suite/ball_in_cup.py, ball_in_cup.xml): spec, model
// facts, the rejection-sampled start, and the in-cup reward on constructed states.
#include <gtest/gtest.h>

#include <cmath>

#include "envs/dmc_env.h"

namespace skipframe {
namespace {

constexpr const char* kTask = "ball_in_cup-catch";

// Puts the cup and ball at the given coordinates, at rest, and recomputes positions.
void place(Physics& physics, double cup_x, double cup_z, double ball_x, double ball_z) {
  physics.joint_qpos("cup_x") = cup_x;
  physics.joint_qpos("cup_z") = cup_z;
  physics.joint_qpos("ball_x") = ball_x;
  physics.joint_qpos("ball_z") = ball_z;
  for (int i = 0; i < physics.model()->nv; ++i) physics.data()->qvel[i] = 0.0;
  physics.forward_without_actuation();
}

TEST(BallInCupCatch, SpecMatchesDmControl) {
  const auto env = make_env(kTask, EnvOptions{});
  const EnvSpec& spec = env->spec();
  EXPECT_EQ(spec.state_dim, 8);  // position 4, velocity 4
  EXPECT_EQ(spec.action_dim, 2);
  EXPECT_EQ(spec.action_low, (std::vector<double>{-1.0, -1.0}));
  EXPECT_EQ(spec.action_high, (std::vector<double>{1.0, 1.0}));
  EXPECT_DOUBLE_EQ(spec.physics_timestep, 0.002);  // MuJoCo's default: the XML sets none
  EXPECT_EQ(spec.n_sub_steps, 10);
  EXPECT_DOUBLE_EQ(spec.control_timestep, 0.02);
  EXPECT_EQ(spec.episode_steps, 1000);
  EXPECT_EQ(spec.default_action_repeat, 4);
  EXPECT_EQ(spec.camera, "cam0");
}

TEST(BallInCupCatch, EpisodeIsExactly1000ControlSteps) {
  const auto env = make_env(kTask, EnvOptions{});
  env->reset(0);
  const std::vector<double> zero(2, 0.0);
  for (int step = 1; step < 1000; ++step) ASSERT_FALSE(env->step(zero).last()) << "step " << step;
  const TimeStep last = env->step(zero);
  EXPECT_TRUE(last.last());
  EXPECT_EQ(last.discount, 1.0);
  EXPECT_NEAR(env->physics().time(), 20.0, 1e-9);  // time_limit 20 s
  EXPECT_ANY_THROW(env->step(zero));
}

TEST(BallInCupCatch, ModelFacts) {
  const auto env = make_env(kTask, EnvOptions{});
  const Physics& physics = env->physics();
  const mjModel* m = physics.model();
  EXPECT_EQ(m->opt.integrator, mjINT_EULER);
  ASSERT_EQ(m->njnt, 4);
  ASSERT_EQ(m->nq, 4);
  const char* joints[] = {"cup_x", "cup_z", "ball_x", "ball_z"};
  for (int j = 0; j < 4; ++j) {
    const int id = physics.joint_id(joints[j]);
    EXPECT_EQ(id, j) << joints[j];  // qpos order is dm_control's position observation
    EXPECT_EQ(m->jnt_type[id], mjJNT_SLIDE) << joints[j];
    EXPECT_FALSE(m->jnt_limited[id]) << joints[j];
    const bool cup = j < 2;
    EXPECT_DOUBLE_EQ(m->dof_damping[m->jnt_dofadr[id]], cup ? 3.0 : 0.0) << joints[j];
    EXPECT_DOUBLE_EQ(m->jnt_stiffness[id], cup ? 20.0 : 0.0) << joints[j];
  }
  ASSERT_EQ(m->nu, 2);
  EXPECT_EQ(m->actuator_trnid[0], physics.joint_id("cup_x"));
  EXPECT_EQ(m->actuator_trnid[2], physics.joint_id("cup_z"));
  for (int a = 0; a < 2; ++a) EXPECT_DOUBLE_EQ(m->actuator_gear[6 * a], 5.0);

  // The string: a limited spatial tendon of length at most 0.3 from the ball's site to the cup's.
  ASSERT_EQ(m->ntendon, 1);
  const int string = physics.id(mjOBJ_TENDON, "string");
  EXPECT_TRUE(m->tendon_limited[string]);
  EXPECT_DOUBLE_EQ(m->tendon_range[2 * string], 0.0);
  EXPECT_DOUBLE_EQ(m->tendon_range[2 * string + 1], 0.3);
  EXPECT_DOUBLE_EQ(m->tendon_width[string], 0.003);
  ASSERT_EQ(m->tendon_num[string], 2);
  const int first_wrap = m->tendon_adr[string];
  EXPECT_EQ(m->wrap_type[first_wrap], mjWRAP_SITE);
  EXPECT_EQ(m->wrap_objid[first_wrap], physics.site_id("ball"));
  EXPECT_EQ(m->wrap_objid[first_wrap + 1], physics.site_id("cup"));

  // Reward geometry: target box half-sizes, its place in the cup, its hidden group, ball radius.
  const int target = physics.site_id("target");
  EXPECT_EQ(m->site_type[target], mjGEOM_BOX);
  EXPECT_DOUBLE_EQ(m->site_size[3 * target + 0], 0.05);
  EXPECT_DOUBLE_EQ(m->site_size[3 * target + 1], 0.006);
  EXPECT_DOUBLE_EQ(m->site_size[3 * target + 2], 0.05);
  EXPECT_DOUBLE_EQ(m->site_pos[3 * target + 2], -0.05);
  EXPECT_EQ(m->site_bodyid[target], physics.body_id("cup"));
  EXPECT_EQ(m->site_group[target], 4);
  EXPECT_DOUBLE_EQ(m->geom_size[3 * physics.geom_id("ball")], 0.025);
  EXPECT_DOUBLE_EQ(m->body_pos[3 * physics.body_id("cup") + 2], 0.6);
  EXPECT_DOUBLE_EQ(m->body_pos[3 * physics.body_id("ball") + 2], 0.2);
  EXPECT_EQ(m->ncam, 2);
  EXPECT_EQ(physics.id(mjOBJ_CAMERA, "cam0"), 0);
}

TEST(BallInCupCatch, StartIsTheFirstContactFreeDrawInDmControlOrder) {
  // An independent replay of dm_control's loop: draw (ball_x, ball_z) pairs from the same seed
  // and take the first that a fresh physics finds contact-free.
  const auto env = make_env(kTask, EnvOptions{});
  Physics probe("ball_in_cup.xml");
  int rejected_somewhere = 0;
  for (std::uint32_t seed = 0; seed < 200; ++seed) {
    const std::vector<double> state = env->reset(seed).state;
    EXPECT_EQ(env->physics().data()->ncon, 0) << "seed " << seed;
    RandomState random(seed);
    double x = 0.0, z = 0.0;
    int draws = 0;
    do {
      x = random.uniform(-0.2, 0.2);
      z = random.uniform(0.2, 0.5);
      probe.reset();
      probe.joint_qpos("ball_x") = x;
      probe.joint_qpos("ball_z") = z;
      probe.forward_without_actuation();
      ++draws;
    } while (probe.data()->ncon > 0);
    if (draws > 1) ++rejected_somewhere;
    ASSERT_EQ(state.size(), 8u);
    EXPECT_EQ(state[0], 0.0) << "seed " << seed;  // the cup starts at rest in place
    EXPECT_EQ(state[1], 0.0) << "seed " << seed;
    EXPECT_EQ(state[2], x) << "seed " << seed;
    EXPECT_EQ(state[3], z) << "seed " << seed;
    EXPECT_GE(x, -0.2);
    EXPECT_LT(x, 0.2);
    EXPECT_GE(z, 0.2);
    EXPECT_LT(z, 0.5);
    for (int i = 4; i < 8; ++i) EXPECT_EQ(state[i], 0.0) << "seed " << seed;
  }
  // Some seeds must hit the cup first, or the rejection branch was never exercised.
  EXPECT_GT(rejected_somewhere, 0);
}

TEST(BallInCupCatch, ObservationIsQposThenQvel) {
  const auto env = make_env(kTask, EnvOptions{});
  env->reset(3);
  const TimeStep step = env->step({0.7, -0.4});
  const mjData* d = env->physics().data();
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(step.state[i], d->qpos[i]);
    EXPECT_EQ(step.state[4 + i], d->qvel[i]);
  }
}

TEST(BallInCupCatch, RewardIsOneOnlyWithTheBallInsideTheCup) {
  const auto env = make_env(kTask, EnvOptions{});
  env->reset(0);
  Physics& physics = env->physics();
  const Task& task = env->task();
  // The target's centre is 0.05 below the cup body (at z 0.6 + cup_z); the ball body rests at
  // z 0.2 + ball_z, so ball_z = 0.35 + cup_z centres it.
  place(physics, 0.0, 0.0, 0.0, 0.35);
  EXPECT_EQ(task.reward(physics), 1.0);
  place(physics, 0.1, -0.05, 0.1, 0.30);  // the cup moved, the ball with it
  EXPECT_EQ(task.reward(physics), 1.0);
  // The bound is |offset| < 0.05 - 0.025 = 0.025, per axis.
  place(physics, 0.0, 0.0, 0.024, 0.35 - 0.024);
  EXPECT_EQ(task.reward(physics), 1.0);
  place(physics, 0.0, 0.0, 0.026, 0.35);
  EXPECT_EQ(task.reward(physics), 0.0);
  place(physics, 0.0, 0.0, 0.0, 0.35 + 0.026);
  EXPECT_EQ(task.reward(physics), 0.0);
  place(physics, 0.0, 0.0, 0.2, 0.0);  // hanging beside the cup
  EXPECT_EQ(task.reward(physics), 0.0);
  place(physics, 0.0, 0.0, 0.0, 0.0);  // hanging straight below
  EXPECT_EQ(task.reward(physics), 0.0);
}

TEST(BallInCupCatch, StringIsDrawnAndTargetIsNot) {
  // dm_control's pixels show the string (tendons are drawn by default) but not the group-4
  // target box. Hiding the string must change the frame; showing the target group must too.
  const auto env = make_env(kTask, EnvOptions{});
  env->reset(0);
  mjModel* m = env->physics().model();
  const std::vector<std::uint8_t> as_dm_control = env->render();
  const int string = env->physics().id(mjOBJ_TENDON, "string");
  const float saved_alpha = m->tendon_rgba[4 * string + 3];
  m->tendon_rgba[4 * string + 3] = 0.0f;
  EXPECT_NE(env->render(), as_dm_control) << "the string is not visible";
  m->tendon_rgba[4 * string + 3] = saved_alpha;
  EXPECT_EQ(env->render(), as_dm_control);
  const int target = env->physics().site_id("target");
  m->site_group[target] = 0;
  EXPECT_NE(env->render(), as_dm_control) << "the target box would be visible in group 0";
}

}  // namespace
}  // namespace skipframe
