// walker-walk against dm_control 1.0.7 (suite/walker.py, walker.xml; facts in
// docs/tasks.md, "walker-walk"): spec, model, the randomizer's draw order, observation
// layout and reward = (3 standing + upright) / 4 * (5 move + 1) / 6.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "envs/dmc_env.h"

namespace skipframe {
namespace {

constexpr double kPi = 3.14159265358979323846;
double radians(double degrees) { return degrees * kPi / 180.0; }

// Mass at density 1000 of a capsule of radius r and half-length h.
double capsule_mass(double r, double h) { return 1000.0 * (kPi * r * r * 2.0 * h + 4.0 / 3.0 * kPi * r * r * r); }

struct LegJoint {
  const char* name;
  double lower_degrees, upper_degrees, gear;
};
// walker.xml's leg hinges, in joint (and draw) order.
const LegJoint kLegJoints[] = {{"right_hip", -20, 100, 100}, {"right_knee", -150, 0, 50}, {"right_ankle", -45, 45, 20},
                               {"left_hip", -20, 100, 100},  {"left_knee", -150, 0, 50},  {"left_ankle", -45, 45, 20}};

std::unique_ptr<DmcEnv> walker() { return make_env("walker-walk", EnvOptions{}); }

TEST(WalkerWalk, SpecMatchesDmControl) {
  const auto env = walker();
  const EnvSpec& spec = env->spec();
  EXPECT_EQ(spec.state_dim, 24);  // orientations 14 + height 1 + velocity 9
  EXPECT_EQ(spec.action_dim, 6);
  EXPECT_EQ(spec.action_low, std::vector<double>(6, -1.0));
  EXPECT_EQ(spec.action_high, std::vector<double>(6, 1.0));
  EXPECT_DOUBLE_EQ(spec.physics_timestep, 0.0025);
  EXPECT_EQ(spec.n_sub_steps, 10);  // control_timestep 0.025
  EXPECT_DOUBLE_EQ(spec.control_timestep, 0.025);
  EXPECT_EQ(spec.episode_steps, 1000);
  EXPECT_EQ(spec.default_action_repeat, 2);
  EXPECT_EQ(spec.camera, "side");
  EXPECT_EQ(env->physics().id(mjOBJ_CAMERA, "side"), 0);
}

TEST(WalkerWalk, EpisodeIsExactlyTwentyFiveSecondsOfThousandSteps) {
  const auto env = walker();
  TimeStep step = env->reset(3);
  const std::vector<double> zero(6, 0.0);
  for (int i = 1; i <= 1000; ++i) {
    step = env->step(zero, false);
    ASSERT_EQ(step.type, i < 1000 ? StepType::Mid : StepType::Last) << "step " << i;
    ASSERT_EQ(step.discount, 1.0);
  }
  EXPECT_NEAR(env->physics().time(), 25.0, 1e-9);
  EXPECT_ANY_THROW(env->step(zero));
}

TEST(WalkerWalk, ModelMatchesWalkerXml) {
  const auto env = walker();
  const Physics& physics = env->physics();
  const mjModel* m = physics.model();
  EXPECT_EQ(m->opt.integrator, mjINT_EULER);
  // Body order is the orientation observation's order (xmat[1:8]).
  const char* bodies[] = {"world", "torso", "right_thigh", "right_leg", "right_foot", "left_thigh", "left_leg", "left_foot"};
  ASSERT_EQ(m->nbody, 8);
  for (int body = 0; body < 8; ++body) EXPECT_EQ(physics.body_id(bodies[body]), body) << bodies[body];
  ASSERT_EQ(m->njnt, 9);
  ASSERT_EQ(m->nu, 6);
  const char* roots[] = {"rootz", "rootx", "rooty"};
  const int root_types[] = {mjJNT_SLIDE, mjJNT_SLIDE, mjJNT_HINGE};
  for (int i = 0; i < 3; ++i) {
    const int joint = physics.joint_id(roots[i]);
    EXPECT_EQ(joint, i);
    EXPECT_EQ(m->jnt_type[joint], root_types[i]);
    EXPECT_FALSE(m->jnt_limited[joint]);
    EXPECT_EQ(m->dof_damping[m->jnt_dofadr[joint]], 0.0);
    EXPECT_EQ(m->dof_armature[m->jnt_dofadr[joint]], 0.0);
  }
  for (int i = 0; i < 6; ++i) {
    const LegJoint& leg = kLegJoints[i];
    SCOPED_TRACE(leg.name);
    const int joint = physics.joint_id(leg.name);
    EXPECT_EQ(joint, 3 + i);
    EXPECT_EQ(m->jnt_type[joint], mjJNT_HINGE);
    EXPECT_TRUE(m->jnt_limited[joint]);
    EXPECT_NEAR(m->jnt_range[2 * joint], radians(leg.lower_degrees), 1e-12);
    EXPECT_NEAR(m->jnt_range[2 * joint + 1], radians(leg.upper_degrees), 1e-12);
    EXPECT_DOUBLE_EQ(m->dof_damping[m->jnt_dofadr[joint]], 0.1);
    EXPECT_DOUBLE_EQ(m->dof_armature[m->jnt_dofadr[joint]], 0.01);
    EXPECT_DOUBLE_EQ(m->jnt_solimp[mjNIMP * joint + 0], 0.0);
    EXPECT_DOUBLE_EQ(m->jnt_solimp[mjNIMP * joint + 1], 0.99);
    EXPECT_DOUBLE_EQ(m->jnt_solimp[mjNIMP * joint + 2], 0.01);
    EXPECT_DOUBLE_EQ(m->jnt_axis[3 * joint + 1], -1.0);  // the walker class's axis 0 -1 0
    const int motor = physics.id(mjOBJ_ACTUATOR, leg.name);
    EXPECT_EQ(motor, i);
    EXPECT_EQ(m->actuator_trnid[2 * motor], joint);
    EXPECT_EQ(m->actuator_gear[6 * motor], leg.gear);
  }
  // Limbs collide with the floor only; friction .7.
  const int floor = physics.geom_id("floor");
  const int thigh = physics.geom_id("right_thigh");
  EXPECT_EQ(m->geom_conaffinity[floor], 1);
  EXPECT_EQ(m->geom_conaffinity[thigh], 0);
  EXPECT_EQ(m->geom_contype[thigh], 1);
  EXPECT_DOUBLE_EQ(m->geom_friction[3 * thigh], 0.7);
  ASSERT_EQ(m->nsensor, 1);
  EXPECT_EQ(m->sensor_type[0], mjSENS_SUBTREELINVEL);
  EXPECT_EQ(m->sensor_objid[0], physics.body_id("torso"));
  ASSERT_EQ(m->ncam, 2);
  EXPECT_EQ(m->cam_mode[0], mjCAMLIGHT_TRACKCOM);
  EXPECT_DOUBLE_EQ(m->cam_pos[1], -2.0);
  EXPECT_DOUBLE_EQ(m->cam_pos[2], 0.7);
  EXPECT_EQ(physics.id(mjOBJ_CAMERA, "back"), 1);
}

TEST(WalkerWalk, BodyMassesComeFromCapsuleVolumes) {
  const auto env = walker();
  const Physics& physics = env->physics();
  const double* mass = physics.model()->body_mass;
  EXPECT_NEAR(mass[physics.body_id("torso")], capsule_mass(0.07, 0.3), 1e-9);
  for (const char* side : {"right", "left"}) {
    const std::string prefix = side;
    EXPECT_NEAR(mass[physics.body_id(prefix + "_thigh")], capsule_mass(0.05, 0.225), 1e-9);
    EXPECT_NEAR(mass[physics.body_id(prefix + "_leg")], capsule_mass(0.04, 0.25), 1e-9);
    EXPECT_NEAR(mass[physics.body_id(prefix + "_foot")], capsule_mass(0.05, 0.1), 1e-9);
  }
}

TEST(WalkerWalk, ResetDrawsPitchThenLegAnglesLeavingTheSlidesAtZero) {
  // randomize_limited_and_rotational_joints: rootz and rootx are unlimited slides (untouched);
  // rooty ~ U(-pi, pi), then right hip, knee, ankle and left hip, knee, ankle ~ U(range).
  const auto env = walker();
  const Physics& physics = env->physics();
  const mjModel* m = physics.model();
  for (std::uint32_t seed = 0; seed < 100; ++seed) {
    SCOPED_TRACE(seed);
    env->reset(seed);
    const mjData* d = physics.data();
    RandomState expected(seed);
    EXPECT_EQ(d->qpos[0], 0.0);
    EXPECT_EQ(d->qpos[1], 0.0);
    EXPECT_EQ(d->qpos[2], expected.uniform(-kPi, kPi));
    for (int i = 0; i < 6; ++i) {
      const int joint = 3 + i;
      const double lower = m->jnt_range[2 * joint], upper = m->jnt_range[2 * joint + 1];
      const double q = d->qpos[joint];
      EXPECT_EQ(q, expected.uniform(lower, upper)) << kLegJoints[i].name;
      EXPECT_GE(q, lower);
      EXPECT_LT(q, upper);
    }
    for (int i = 0; i < m->nv; ++i) EXPECT_EQ(d->qvel[i], 0.0);
    EXPECT_EQ(env->random().serialize(), expected.serialize());  // seven draws, no more
  }
}

TEST(WalkerWalk, ObservationIsBodyOrientationsTorsoHeightThenQvel) {
  const auto env = walker();
  env->reset(7);  // a random pose, so the orientations differ from body to body
  Physics& physics = env->physics();
  mjData* d = physics.data();
  for (int i = 0; i < 9; ++i) d->qvel[i] = 0.1 * (i + 1);
  physics.forward_without_actuation();
  std::vector<double> observed;
  env->task().observation(physics, observed);
  ASSERT_EQ(observed.size(), 24u);
  for (int body = 1; body < 8; ++body) {
    EXPECT_EQ(observed[2 * (body - 1)], d->xmat[9 * body + 0]) << body;      // xx
    EXPECT_EQ(observed[2 * (body - 1) + 1], d->xmat[9 * body + 2]) << body;  // xz
  }
  EXPECT_EQ(observed[14], d->xpos[3 * physics.body_id("torso") + 2]);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(observed[15 + i], d->qvel[i]);
  // The planar bodies' orientations are rotations about y: xx = cos, xz = sin of the pitch.
  for (int body = 1; body < 8; ++body) {
    EXPECT_NEAR(observed[2 * (body - 1)] * observed[2 * (body - 1)] +
                    observed[2 * (body - 1) + 1] * observed[2 * (body - 1) + 1], 1.0, 1e-12);
  }
}

// Reward of the default (straight, upright) pose raised by `rise`, pitched by `pitch` and moving
// forward at `speed` as one body.
double reward_of(DmcEnv& env, double rise, double pitch, double speed) {
  Physics& physics = env.physics();
  physics.reset();
  physics.joint_qpos("rootz") = rise;
  physics.joint_qpos("rooty") = pitch;
  physics.joint_qvel("rootx") = speed;
  physics.forward_without_actuation();
  EXPECT_NEAR(physics.sensor("torso_subtreelinvel")[0], speed, 1e-12);
  return env.task().reward(physics);
}

TEST(WalkerWalk, StandingTallUprightAtOneMetrePerSecondGivesOne) {
  const auto env = walker();
  EXPECT_DOUBLE_EQ(reward_of(*env, 0.0, 0.0, 1.0), 1.0);  // torso at 1.3 m
  EXPECT_DOUBLE_EQ(reward_of(*env, -0.1, 0.0, 1.0), 1.0);  // torso at exactly 1.2 m
  EXPECT_DOUBLE_EQ(reward_of(*env, 0.0, 0.0, 3.0), 1.0);
}

TEST(WalkerWalk, MoveRewardIsSpeedClippedToZeroOne) {
  const auto env = walker();
  for (double speed : {-1.0, 0.0, 0.25, 0.5, 0.9}) {
    SCOPED_TRACE(speed);
    const double move = std::clamp(speed, 0.0, 1.0);
    EXPECT_NEAR(reward_of(*env, 0.0, 0.0, speed), (5.0 * move + 1.0) / 6.0, 1e-12);
  }
}

TEST(WalkerWalk, LowTorsoFollowsTheGaussianStandingTerm) {
  const auto env = walker();
  // Torso at 0.9 m: standing = 0.1^(((1.2 - 0.9) / 0.6)^2) = 0.1^0.25; upright 1; moving at 1 m/s.
  const double standing = std::pow(0.1, 0.25);
  EXPECT_NEAR(reward_of(*env, -0.4, 0.0, 1.0), (3.0 * standing + 1.0) / 4.0, 1e-12);
  // At 0.6 m (one margin below 1.2) standing is exactly the value at the margin, 0.1.
  EXPECT_NEAR(reward_of(*env, -0.7, 0.0, 1.0), (3.0 * 0.1 + 1.0) / 4.0, 1e-12);
}

TEST(WalkerWalk, UpsideDownLosesTheUprightQuarter) {
  const auto env = walker();
  // Pitched by pi about the torso origin at 1.3 m the torso stays tall but its z axis points down:
  // upright = (1 + cos pitch) / 2 = 0, stand = 3/4.
  EXPECT_NEAR(reward_of(*env, 0.0, kPi, 1.0), 0.75, 1e-12);
  EXPECT_NEAR(reward_of(*env, 0.0, kPi / 2.0, 1.0), (3.0 + 0.5) / 4.0, 1e-12);
}

}  // namespace
}  // namespace skipframe
