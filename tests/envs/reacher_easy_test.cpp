// reacher-easy against dm_control 1.0.7 (suite/reacher.py, reacher.xml): spec, model facts, the
// randomised start (joints, then target angle and radius, mutating the model), and the touch
// reward on constructed states.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "envs/dmc_env.h"

namespace skipframe {
namespace {

constexpr const char* kTask = "reacher-easy";

// Moves the target geom (a model mutation, as the task does) to (x, y) and recomputes positions.
void put_target(Physics& physics, double x, double y) {
  const int target = physics.geom_id("target");
  physics.model()->geom_pos[3 * target + 0] = x;
  physics.model()->geom_pos[3 * target + 1] = y;
  physics.forward_without_actuation();
}

TEST(ReacherEasy, SpecMatchesDmControl) {
  const auto env = make_env(kTask, EnvOptions{});
  const EnvSpec& spec = env->spec();
  EXPECT_EQ(spec.state_dim, 6);  // position 2, to_target 2, velocity 2
  EXPECT_EQ(spec.action_dim, 2);
  EXPECT_EQ(spec.action_low, (std::vector<double>{-1.0, -1.0}));
  EXPECT_EQ(spec.action_high, (std::vector<double>{1.0, 1.0}));
  EXPECT_DOUBLE_EQ(spec.physics_timestep, 0.02);
  EXPECT_EQ(spec.n_sub_steps, 1);  // reacher.py gives no control_timestep
  EXPECT_EQ(spec.episode_steps, 1000);
  EXPECT_EQ(spec.default_action_repeat, 4);
  EXPECT_EQ(spec.camera, "fixed");
}

TEST(ReacherEasy, EpisodeIsExactly1000ControlSteps) {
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

TEST(ReacherEasy, ModelFacts) {
  const auto env = make_env(kTask, EnvOptions{});
  const Physics& physics = env->physics();
  const mjModel* m = physics.model();
  EXPECT_TRUE(m->opt.disableflags & mjDSBL_CONTACT);
  ASSERT_EQ(m->njnt, 2);
  const int shoulder = physics.joint_id("shoulder");
  const int wrist = physics.joint_id("wrist");
  EXPECT_EQ(shoulder, 0);
  EXPECT_EQ(wrist, 1);
  EXPECT_FALSE(m->jnt_limited[shoulder]);
  EXPECT_TRUE(m->jnt_limited[wrist]);
  EXPECT_NEAR(m->jnt_range[2 * wrist], -160.0 * M_PI / 180.0, 1e-12);
  EXPECT_NEAR(m->jnt_range[2 * wrist + 1], 160.0 * M_PI / 180.0, 1e-12);
  for (int j = 0; j < 2; ++j) {
    EXPECT_EQ(m->jnt_type[j], mjJNT_HINGE);
    EXPECT_DOUBLE_EQ(m->dof_damping[j], 0.01);
  }
  ASSERT_EQ(m->nu, 2);
  for (int a = 0; a < 2; ++a) {
    EXPECT_DOUBLE_EQ(m->actuator_gear[6 * a], 0.05);
    EXPECT_EQ(m->actuator_trnid[2 * a], a);
  }
  // The target is the seventh world geom; the finger a 1 cm sphere.
  const int target = physics.geom_id("target");
  EXPECT_EQ(target, 6);
  EXPECT_EQ(m->geom_bodyid[target], 0);
  EXPECT_EQ(m->geom_type[target], mjGEOM_SPHERE);
  EXPECT_DOUBLE_EQ(m->geom_pos[3 * target + 2], 0.01);
  const int finger = physics.geom_id("finger");
  EXPECT_EQ(m->geom_type[finger], mjGEOM_SPHERE);
  EXPECT_DOUBLE_EQ(m->geom_size[3 * finger], 0.01);
  EXPECT_EQ(physics.id(mjOBJ_CAMERA, "fixed"), 0);
  EXPECT_EQ(m->ncam, 2);
}

TEST(ReacherEasy, StartFollowsDmControlDrawOrder) {
  // randomizer (shoulder U(-pi, pi), wrist U(wrist range)), then angle U(0, 2pi), radius
  // U(.05, .2); the target sits at (r sin(angle), r cos(angle)) with radius 0.05.
  const auto env = make_env(kTask, EnvOptions{});
  const Physics& physics = env->physics();
  const mjModel* m = physics.model();
  const int target = physics.geom_id("target");
  const double wrist_limit = 160.0 * M_PI / 180.0;
  for (std::uint32_t seed = 0; seed < 200; ++seed) {
    const std::vector<double> state = env->reset(seed).state;
    RandomState random(seed);
    const double shoulder = random.uniform(-M_PI, M_PI);
    const double wrist = random.uniform(m->jnt_range[2], m->jnt_range[3]);
    const double angle = random.uniform(0.0, 2.0 * M_PI);
    const double radius = random.uniform(0.05, 0.20);
    EXPECT_EQ(state[0], shoulder) << "seed " << seed;
    EXPECT_EQ(state[1], wrist) << "seed " << seed;
    EXPECT_LE(std::abs(state[1]), wrist_limit);
    EXPECT_EQ(m->geom_pos[3 * target + 0], radius * std::sin(angle)) << "seed " << seed;
    EXPECT_EQ(m->geom_pos[3 * target + 1], radius * std::cos(angle)) << "seed " << seed;
    EXPECT_DOUBLE_EQ(m->geom_pos[3 * target + 2], 0.01);
    const double target_radius = std::hypot(m->geom_pos[3 * target], m->geom_pos[3 * target + 1]);
    EXPECT_GE(target_radius, 0.05 - 1e-12) << "seed " << seed;
    EXPECT_LE(target_radius, 0.20 + 1e-12) << "seed " << seed;
    EXPECT_EQ(m->geom_size[3 * target], 0.05);
    EXPECT_EQ(state[4], 0.0);
    EXPECT_EQ(state[5], 0.0);
  }
}

TEST(ReacherEasy, EachEnvironmentOwnsItsTarget) {
  // The target lives in the model, so two environments must not see each other's target.
  const auto a = make_env(kTask, EnvOptions{});
  const auto b = make_env(kTask, EnvOptions{});
  a->reset(1);
  b->reset(2);
  const int target = a->physics().geom_id("target");
  const double ax = a->physics().model()->geom_pos[3 * target];
  EXPECT_NE(ax, b->physics().model()->geom_pos[3 * target]);
  b->reset(3);
  EXPECT_EQ(a->physics().model()->geom_pos[3 * target], ax);
}

TEST(ReacherEasy, ObservationLayout) {
  const auto env = make_env(kTask, EnvOptions{});
  env->reset(5);
  const TimeStep step = env->step({0.5, -0.8});
  const Physics& physics = env->physics();
  const mjData* d = physics.data();
  const int target = physics.geom_id("target");
  const int finger = physics.geom_id("finger");
  EXPECT_EQ(step.state[0], d->qpos[0]);
  EXPECT_EQ(step.state[1], d->qpos[1]);
  EXPECT_EQ(step.state[2], d->geom_xpos[3 * target + 0] - d->geom_xpos[3 * finger + 0]);
  EXPECT_EQ(step.state[3], d->geom_xpos[3 * target + 1] - d->geom_xpos[3 * finger + 1]);
  EXPECT_EQ(step.state[4], d->qvel[0]);
  EXPECT_EQ(step.state[5], d->qvel[1]);
}

TEST(ReacherEasy, RewardIsOneWhileTheFingerTouchesTheTarget) {
  const auto env = make_env(kTask, EnvOptions{});
  env->reset(0);
  Physics& physics = env->physics();
  const Task& task = env->task();
  // Arm straight along +x: the finger is at (0.24, 0) (two 0.12 links).
  physics.joint_qpos("shoulder") = 0.0;
  physics.joint_qpos("wrist") = 0.0;
  put_target(physics, 0.24, 0.0);
  EXPECT_NEAR(physics.data()->geom_xpos[3 * physics.geom_id("finger")], 0.24, 1e-12);
  EXPECT_EQ(task.reward(physics), 1.0);
  // Touching means centre distance <= 0.05 + 0.01.
  put_target(physics, 0.24, 0.059);
  EXPECT_EQ(task.reward(physics), 1.0);
  put_target(physics, 0.24, 0.061);
  EXPECT_EQ(task.reward(physics), 0.0);
  put_target(physics, -0.15, 0.1);
  EXPECT_EQ(task.reward(physics), 0.0);
  // Bending the arm onto that far target earns the reward again: wrist folded back to the left.
  physics.joint_qpos("shoulder") = M_PI / 2.0;   // first link along +y to (0, 0.12)
  physics.joint_qpos("wrist") = M_PI / 2.0;      // second link along -x to (-0.12, 0.12)
  put_target(physics, -0.12, 0.12);
  EXPECT_EQ(task.reward(physics), 1.0);
}

TEST(ReacherEasy, TargetIsVisible) {
  // dm_control shows the moved, resized target; making it transparent must change the frame.
  const auto env = make_env(kTask, EnvOptions{});
  env->reset(0);
  mjModel* m = env->physics().model();
  const std::vector<std::uint8_t> as_dm_control = env->render();
  m->geom_rgba[4 * env->physics().geom_id("target") + 3] = 0.0f;
  EXPECT_NE(env->render(), as_dm_control);
}

// A state stored without the target (an older binary's layout) is completed with the target its
// observation reveals: from the float32 observation the store keeps, to float32 precision, on
// every step of an episode; another env's target would not do. finger-spin's damping is in no
// observation, and it enters the dynamics: none is revealed, and the env's own values are used.
TEST(ReacherEasy, AStateStoredWithoutItsTargetIsCompletedFromItsObservation) {
  const auto env = make_env(kTask, EnvOptions{});
  const auto other = make_env(kTask, EnvOptions{});  // the probe's env: another episode's target, or none
  EXPECT_FALSE(env->spec().episode_model_in_dynamics);
  EXPECT_EQ(env->spec().episode_model_dim, 3);
  const int flat = env->physics().flat_state_size();
  TimeStep step = env->reset(9);
  double largest = 0.0;
  for (int t = 0; t < 200; ++t) {
    step = env->step({std::sin(0.1 * t), std::cos(0.07 * t)});
    std::vector<double> observation;
    for (double value : step.state) observation.push_back(static_cast<float>(value));
    std::vector<double> state(step.physics.begin(), step.physics.begin() + flat);
    ASSERT_TRUE(other->complete_physics_state(state, observation));
    ASSERT_EQ(state.size(), step.physics.size());
    for (int i = 0; i < flat; ++i) EXPECT_EQ(state[i], step.physics[i]);
    EXPECT_EQ(state[flat], step.physics[flat]);  // the size
    for (int i = flat + 1; i < flat + 3; ++i) largest = std::max(largest, std::abs(state[i] - step.physics[i]));
  }
  EXPECT_LT(largest, 1e-7);  // float32 rounding of to_target, values below 0.5
  // The store's other values (other's own target) would be far off: the completion did not copy them.
  std::vector<double> own;
  other->physics_state(own);
  EXPECT_GT(std::abs(own[flat + 1] - step.physics[flat + 1]) + std::abs(own[flat + 2] - step.physics[flat + 2]), 1e-3);

  const auto finger = make_env("finger-spin", EnvOptions{});
  EXPECT_TRUE(finger->spec().episode_model_in_dynamics);
  const TimeStep spun = finger->reset(4);
  std::vector<double> bare(spun.physics.begin(), spun.physics.begin() + finger->physics().flat_state_size());
  EXPECT_FALSE(finger->complete_physics_state(bare, spun.state));
  EXPECT_EQ(static_cast<int>(bare.size()), finger->spec().physics_state_dim);
}

}  // namespace
}  // namespace skipframe
