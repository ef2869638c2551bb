// hopper-hop against dm_control 1.0.7 (suite/hopper.py, hopper.xml; facts in
// docs/tasks.md, "hopper-hop"): spec, model, the randomizer's draw order, observation
// layout (including log1p touch) and reward = standing indicator * clip(speed / 2, 0, 1).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "envs/dmc_env.h"

namespace skipframe {
namespace {

constexpr double kPi = 3.14159265358979323846;
double radians(double degrees) { return degrees * kPi / 180.0; }

// Mass at density 1000 of a capsule of radius r between two points `length` apart.
double capsule_mass(double r, double length) {
  return 1000.0 * (kPi * r * r * length + 4.0 / 3.0 * kPi * r * r * r);
}

struct LegJoint {
  const char* name;
  double lower_degrees, upper_degrees, gear;
};
// hopper.xml's hinges below the torso, in joint (and draw) order.
const LegJoint kLegJoints[] = {
    {"waist", -30, 30, 30}, {"hip", -170, 10, 40}, {"knee", 5, 150, 30}, {"ankle", -45, 45, 10}};

std::unique_ptr<DmcEnv> hopper() { return make_env("hopper-hop", EnvOptions{}); }

TEST(HopperHop, SpecMatchesDmControl) {
  const auto env = hopper();
  const EnvSpec& spec = env->spec();
  EXPECT_EQ(spec.state_dim, 15);  // position 6 + velocity 7 + touch 2
  EXPECT_EQ(spec.action_dim, 4);
  EXPECT_EQ(spec.action_low, std::vector<double>(4, -1.0));
  EXPECT_EQ(spec.action_high, std::vector<double>(4, 1.0));
  EXPECT_DOUBLE_EQ(spec.physics_timestep, 0.005);
  EXPECT_EQ(spec.n_sub_steps, 4);  // control_timestep 0.02
  EXPECT_DOUBLE_EQ(spec.control_timestep, 0.02);
  EXPECT_EQ(spec.episode_steps, 1000);
  EXPECT_EQ(spec.default_action_repeat, 4);
  EXPECT_EQ(spec.camera, "cam0");
  EXPECT_EQ(env->physics().id(mjOBJ_CAMERA, "cam0"), 0);
}

TEST(HopperHop, EpisodeIsExactlyTwentySecondsOfThousandSteps) {
  const auto env = hopper();
  TimeStep step = env->reset(3);
  const std::vector<double> zero(4, 0.0);
  for (int i = 1; i <= 1000; ++i) {
    step = env->step(zero, false);
    ASSERT_EQ(step.type, i < 1000 ? StepType::Mid : StepType::Last) << "step " << i;
    ASSERT_EQ(step.discount, 1.0);
  }
  EXPECT_NEAR(env->physics().time(), 20.0, 1e-9);
  EXPECT_ANY_THROW(env->step(zero));
}

TEST(HopperHop, ModelMatchesHopperXml) {
  const auto env = hopper();
  const Physics& physics = env->physics();
  const mjModel* m = physics.model();
  EXPECT_EQ(m->opt.integrator, mjINT_EULER);
  ASSERT_EQ(m->njnt, 7);
  ASSERT_EQ(m->nq, 7);
  ASSERT_EQ(m->nu, 4);
  const char* roots[] = {"rootx", "rootz", "rooty"};
  const int root_types[] = {mjJNT_SLIDE, mjJNT_SLIDE, mjJNT_HINGE};
  for (int i = 0; i < 3; ++i) {
    const int joint = physics.joint_id(roots[i]);
    EXPECT_EQ(joint, i);
    EXPECT_EQ(m->jnt_type[joint], root_types[i]);
    EXPECT_FALSE(m->jnt_limited[joint]);
    EXPECT_EQ(m->dof_damping[m->jnt_dofadr[joint]], 0.0);
    EXPECT_EQ(m->dof_armature[m->jnt_dofadr[joint]], 0.0);
  }
  for (int i = 0; i < 4; ++i) {
    const LegJoint& leg = kLegJoints[i];
    SCOPED_TRACE(leg.name);
    const int joint = physics.joint_id(leg.name);
    EXPECT_EQ(joint, 3 + i);
    EXPECT_EQ(m->jnt_type[joint], mjJNT_HINGE);
    EXPECT_TRUE(m->jnt_limited[joint]);
    EXPECT_NEAR(m->jnt_range[2 * joint], radians(leg.lower_degrees), 1e-12);
    EXPECT_NEAR(m->jnt_range[2 * joint + 1], radians(leg.upper_degrees), 1e-12);
    EXPECT_DOUBLE_EQ(m->dof_damping[m->jnt_dofadr[joint]], 0.05);
    EXPECT_DOUBLE_EQ(m->dof_armature[m->jnt_dofadr[joint]], 0.2);
    const int motor = physics.id(mjOBJ_ACTUATOR, leg.name);
    EXPECT_EQ(motor, i);
    EXPECT_EQ(m->actuator_trnid[2 * motor], joint);
    EXPECT_EQ(m->actuator_gear[6 * motor], leg.gear);
  }
  // Sensors, in dm_control's order.
  ASSERT_EQ(m->nsensor, 3);
  EXPECT_EQ(physics.sensor_id("torso_subtreelinvel"), 0);
  EXPECT_EQ(m->sensor_type[0], mjSENS_SUBTREELINVEL);
  EXPECT_EQ(m->sensor_objid[0], physics.body_id("torso"));
  EXPECT_EQ(m->sensor_type[physics.sensor_id("touch_toe")], mjSENS_TOUCH);
  EXPECT_EQ(m->sensor_objid[physics.sensor_id("touch_toe")], physics.site_id("touch_toe"));
  EXPECT_EQ(m->sensor_objid[physics.sensor_id("touch_heel")], physics.site_id("touch_heel"));
  // Touch zones: spheres of radius .05 at the foot's ends, in hidden group 3.
  const int toe = physics.site_id("touch_toe");
  EXPECT_EQ(m->site_type[toe], mjGEOM_SPHERE);
  EXPECT_DOUBLE_EQ(m->site_size[3 * toe], 0.05);
  EXPECT_EQ(m->site_group[toe], 3);
  EXPECT_EQ(m->site_bodyid[toe], physics.body_id("foot"));
  // Cameras: 0 = cam0 (tracking the centre of mass), 1 = back.
  ASSERT_EQ(m->ncam, 2);
  EXPECT_EQ(m->cam_mode[0], mjCAMLIGHT_TRACKCOM);
  EXPECT_DOUBLE_EQ(m->cam_pos[1], -2.8);
  EXPECT_DOUBLE_EQ(m->cam_pos[2], 0.8);
  EXPECT_EQ(physics.id(mjOBJ_CAMERA, "back"), 1);
}

TEST(HopperHop, BodyMassesComeFromCapsuleVolumes) {
  const auto env = hopper();
  const Physics& physics = env->physics();
  const double* mass = physics.model()->body_mass;
  const double nose_length = std::sqrt(0.07 * 0.07 + 0.01 * 0.01);
  EXPECT_NEAR(mass[physics.body_id("torso")], capsule_mass(0.0653, 0.25) + capsule_mass(0.03, nose_length), 1e-9);
  EXPECT_NEAR(mass[physics.body_id("pelvis")], capsule_mass(0.065, 0.15), 1e-9);
  EXPECT_NEAR(mass[physics.body_id("thigh")], capsule_mass(0.04, 0.33), 1e-9);
  EXPECT_NEAR(mass[physics.body_id("calf")], capsule_mass(0.03, 0.32), 1e-9);
  EXPECT_NEAR(mass[physics.body_id("foot")], capsule_mass(0.04, 0.25), 1e-9);
}

TEST(HopperHop, ResetDrawsPitchThenLegAnglesLeavingTheSlidesAtZero) {
  // randomize_limited_and_rotational_joints: rootx and rootz are unlimited slides (untouched);
  // rooty ~ U(-pi, pi), then waist, hip, knee, ankle ~ U(range), in that order.
  const auto env = hopper();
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
    for (int i = 0; i < 4; ++i) {
      const int joint = 3 + i;
      const double lower = m->jnt_range[2 * joint], upper = m->jnt_range[2 * joint + 1];
      const double q = d->qpos[joint];
      EXPECT_EQ(q, expected.uniform(lower, upper)) << kLegJoints[i].name;
      EXPECT_GE(q, lower);
      EXPECT_LT(q, upper);
    }
    for (int i = 0; i < m->nv; ++i) EXPECT_EQ(d->qvel[i], 0.0);
    EXPECT_EQ(env->random().serialize(), expected.serialize());  // five draws, no more
  }
}

TEST(HopperHop, ObservationIsQposWithoutRootxQvelThenLogTouch) {
  const auto env = hopper();
  env->reset(0);
  Physics& physics = env->physics();
  mjData* d = physics.data();
  // Upright with the foot pushed 1 cm into the floor (foot axis at 0.1 m, radius 0.04 m), so both
  // ends of the foot press on their touch zones.
  physics.reset();
  physics.joint_qpos("rootz") = -0.07;
  for (int i = 0; i < 7; ++i) d->qvel[i] = 0.1 * (i + 1);
  physics.forward_without_actuation();  // touch is an acceleration-stage sensor: mj_forward fills it
  const double toe = physics.sensor("touch_toe")[0];
  const double heel = physics.sensor("touch_heel")[0];
  EXPECT_GT(toe, 0.0);
  EXPECT_GT(heel, 0.0);
  std::vector<double> observed;
  env->task().observation(physics, observed);
  ASSERT_EQ(observed.size(), 15u);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(observed[i], d->qpos[i + 1]);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(observed[6 + i], d->qvel[i]);
  EXPECT_DOUBLE_EQ(observed[13], std::log1p(toe));
  EXPECT_DOUBLE_EQ(observed[14], std::log1p(heel));

  // In the air, nothing touches: log1p(0) = 0.
  physics.reset();
  physics.joint_qpos("rootz") = 0.5;
  physics.forward_without_actuation();
  observed.clear();
  env->task().observation(physics, observed);
  EXPECT_EQ(observed[13], 0.0);
  EXPECT_EQ(observed[14], 0.0);
}

// Reward of a pose (rooty pitch, hip and knee angles) moving forward at `speed` as one body.
double reward_of(DmcEnv& env, double pitch, double hip, double knee, double speed) {
  Physics& physics = env.physics();
  physics.reset();
  physics.joint_qpos("rooty") = pitch;
  physics.joint_qpos("hip") = hip;
  physics.joint_qpos("knee") = knee;
  physics.joint_qvel("rootx") = speed;
  physics.forward_without_actuation();
  EXPECT_NEAR(physics.sensor("torso_subtreelinvel")[0], speed, 1e-12);
  return env.task().reward(physics);
}

double torso_over_foot(const Physics& physics) {
  const mjData* d = physics.data();
  return d->xipos[3 * physics.body_id("torso") + 2] - d->xipos[3 * physics.body_id("foot") + 2];
}

TEST(HopperHop, StandingAndFastGivesOne) {
  const auto env = hopper();
  EXPECT_DOUBLE_EQ(reward_of(*env, 0.0, 0.0, 0.0, 2.0), 1.0);
  EXPECT_GT(torso_over_foot(env->physics()), 0.6);  // the straight leg is ~0.97 m
  EXPECT_DOUBLE_EQ(reward_of(*env, 0.0, 0.0, 0.0, 5.0), 1.0);
}

TEST(HopperHop, StandingRewardIsSpeedOverTwoClipped) {
  const auto env = hopper();
  for (double speed : {-1.0, 0.0, 0.4, 1.0, 1.5, 1.99}) {
    SCOPED_TRACE(speed);
    EXPECT_NEAR(reward_of(*env, 0.0, 0.0, 0.0, speed), std::clamp(speed / 2.0, 0.0, 1.0), 1e-12);
  }
}

TEST(HopperHop, TorsoLessThanSixtyCentimetresAboveTheFootGivesZero) {
  const auto env = hopper();
  // Lying on its side (pitched 90 degrees): torso and foot at about the same height.
  EXPECT_EQ(reward_of(*env, kPi / 2.0, 0.0, 0.0, 5.0), 0.0);
  EXPECT_LT(torso_over_foot(env->physics()), 0.6);
  // Upside down: the torso is below the foot.
  EXPECT_EQ(reward_of(*env, kPi, 0.0, 0.0, 5.0), 0.0);
  EXPECT_LT(torso_over_foot(env->physics()), 0.0);
  // Crouched: hip and knee folded (-90 and 150 degrees) bring the torso down towards the foot.
  EXPECT_EQ(reward_of(*env, 0.0, radians(-90), radians(150), 5.0), 0.0);
  EXPECT_LT(torso_over_foot(env->physics()), 0.6);
}

}  // namespace
}  // namespace skipframe
