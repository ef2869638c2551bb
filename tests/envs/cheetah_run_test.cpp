// cheetah-run against dm_control 1.0.7 (suite/cheetah.py, cheetah.xml; facts in
// docs/tasks.md, "cheetah-run"): spec, model, reset draws and settling, observation
// layout and the reward's closed form clip(speed / 10, 0, 1).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "envs/dmc_env.h"

namespace skipframe {
namespace {

constexpr double kPi = 3.14159265358979323846;
double radians(double degrees) { return degrees * kPi / 180.0; }

// Volume of a capsule of radius r and half-length h (cylinder plus two half-spheres).
double capsule_volume(double r, double h) { return kPi * r * r * 2.0 * h + 4.0 / 3.0 * kPi * r * r * r; }

struct LegJoint {
  const char* name;
  double lower_degrees, upper_degrees, stiffness, damping, gear;
};
// cheetah.xml's leg hinges in joint (and draw) order.
const LegJoint kLegJoints[] = {
    {"bthigh", -30, 60, 240, 6, 120}, {"bshin", -50, 50, 180, 4.5, 90}, {"bfoot", -230, 50, 120, 3, 60},
    {"fthigh", -57, 0.4, 180, 4.5, 90}, {"fshin", -70, 50, 120, 3, 60}, {"ffoot", -28, 28, 60, 1.5, 30},
};

std::unique_ptr<DmcEnv> cheetah() { return make_env("cheetah-run", EnvOptions{}); }

TEST(CheetahRun, SpecMatchesDmControl) {
  const auto env = cheetah();
  const EnvSpec& spec = env->spec();
  EXPECT_EQ(spec.state_dim, 17);  // position 8 + velocity 9
  EXPECT_EQ(spec.action_dim, 6);
  EXPECT_EQ(spec.action_low, std::vector<double>(6, -1.0));
  EXPECT_EQ(spec.action_high, std::vector<double>(6, 1.0));
  EXPECT_DOUBLE_EQ(spec.physics_timestep, 0.01);
  EXPECT_EQ(spec.n_sub_steps, 1);  // cheetah.py sets no control_timestep
  EXPECT_DOUBLE_EQ(spec.control_timestep, 0.01);
  EXPECT_EQ(spec.episode_steps, 1000);
  EXPECT_EQ(spec.default_action_repeat, 4);
  EXPECT_EQ(spec.camera, "side");
  EXPECT_EQ(env->physics().id(mjOBJ_CAMERA, "side"), 0);  // dm_control's camera_id=0
}

TEST(CheetahRun, EpisodeIsExactlyTenSecondsOfThousandSteps) {
  const auto env = cheetah();
  TimeStep step = env->reset(3);
  EXPECT_EQ(env->physics().time(), 0.0);  // the 200 settling steps do not count
  const std::vector<double> zero(6, 0.0);
  for (int i = 1; i <= 1000; ++i) {
    step = env->step(zero, false);
    ASSERT_EQ(step.type, i < 1000 ? StepType::Mid : StepType::Last) << "step " << i;
    ASSERT_EQ(step.discount, 1.0);
  }
  EXPECT_NEAR(env->physics().time(), 10.0, 1e-9);
  EXPECT_ANY_THROW(env->step(zero));
}

TEST(CheetahRun, ModelMatchesCheetahXml) {
  const auto env = cheetah();
  const Physics& physics = env->physics();
  const mjModel* m = physics.model();
  EXPECT_EQ(m->opt.integrator, mjINT_EULER);
  ASSERT_EQ(m->njnt, 9);
  ASSERT_EQ(m->nq, 9);
  ASSERT_EQ(m->nv, 9);
  ASSERT_EQ(m->nu, 6);
  // Root: rootx, rootz slides and rooty hinge, unlimited and without springs, damping or armature.
  const char* roots[] = {"rootx", "rootz", "rooty"};
  const int root_types[] = {mjJNT_SLIDE, mjJNT_SLIDE, mjJNT_HINGE};
  for (int i = 0; i < 3; ++i) {
    const int joint = physics.joint_id(roots[i]);
    EXPECT_EQ(joint, i);
    EXPECT_EQ(m->jnt_type[joint], root_types[i]);
    EXPECT_FALSE(m->jnt_limited[joint]);
    EXPECT_EQ(m->jnt_stiffness[joint], 0.0);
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
    EXPECT_EQ(m->jnt_stiffness[joint], leg.stiffness);
    EXPECT_EQ(m->dof_damping[m->jnt_dofadr[joint]], leg.damping);
    EXPECT_DOUBLE_EQ(m->dof_armature[m->jnt_dofadr[joint]], 0.1);
    const int motor = physics.id(mjOBJ_ACTUATOR, leg.name);
    EXPECT_EQ(motor, i);
    EXPECT_EQ(m->actuator_trnid[2 * motor], joint);
    EXPECT_EQ(m->actuator_gear[6 * motor], leg.gear);
    EXPECT_TRUE(m->actuator_ctrllimited[motor]);
  }
  // The radian values quoted in docs/tasks.md.
  EXPECT_NEAR(m->jnt_range[2 * physics.joint_id("bfoot")], -4.01426, 1e-5);
  EXPECT_NEAR(m->jnt_range[2 * physics.joint_id("fthigh") + 1], 0.00698132, 1e-8);
  // Sensor: subtree linear velocity of the torso, the reward's speed.
  ASSERT_EQ(m->nsensor, 1);
  const int sensor = physics.sensor_id("torso_subtreelinvel");
  EXPECT_EQ(m->sensor_type[sensor], mjSENS_SUBTREELINVEL);
  EXPECT_EQ(m->sensor_objid[sensor], physics.body_id("torso"));
  // Cameras: 0 = side (tracking the centre of mass, 3 m to the side), 1 = back.
  ASSERT_EQ(m->ncam, 2);
  EXPECT_EQ(m->cam_mode[0], mjCAMLIGHT_TRACKCOM);
  EXPECT_DOUBLE_EQ(m->cam_pos[1], -3.0);
  EXPECT_EQ(physics.id(mjOBJ_CAMERA, "back"), 1);
  // Body geoms: friction .4 .1 .1, condim 3.
  const int shin = physics.geom_id("bshin");
  EXPECT_DOUBLE_EQ(m->geom_friction[3 * shin], 0.4);
  EXPECT_DOUBLE_EQ(m->geom_friction[3 * shin + 1], 0.1);
  EXPECT_EQ(m->geom_condim[shin], 3);
  const int ground = physics.geom_id("ground");
  EXPECT_EQ(m->geom_type[ground], mjGEOM_PLANE);
  EXPECT_DOUBLE_EQ(m->geom_size[3 * ground], 100.0);
  EXPECT_DOUBLE_EQ(m->geom_pos[3 * ground], 98.0);
}

TEST(CheetahRun, MassesAreFourteenKilogramsSharedByGeomVolume) {
  // settotalmass=14 rescales the density-derived masses, so each body keeps its volume share.
  const auto env = cheetah();
  const Physics& physics = env->physics();
  const mjModel* m = physics.model();
  struct BodyVolume {
    const char* body;
    double volume;
  };
  const BodyVolume bodies[] = {
      {"torso", capsule_volume(0.046, 0.5) + capsule_volume(0.046, 0.15)},  // torso + head
      {"bthigh", capsule_volume(0.046, 0.145)}, {"bshin", capsule_volume(0.046, 0.15)},
      {"bfoot", capsule_volume(0.046, 0.094)},  {"fthigh", capsule_volume(0.046, 0.133)},
      {"fshin", capsule_volume(0.046, 0.106)},  {"ffoot", capsule_volume(0.046, 0.07)},
  };
  double total_volume = 0.0;
  for (const BodyVolume& b : bodies) total_volume += b.volume;
  double total_mass = 0.0;
  for (int body = 0; body < m->nbody; ++body) total_mass += m->body_mass[body];
  EXPECT_NEAR(total_mass, 14.0, 1e-9);
  for (const BodyVolume& b : bodies) {
    EXPECT_NEAR(m->body_mass[physics.body_id(b.body)], 14.0 * b.volume / total_volume, 1e-9) << b.body;
  }
}

TEST(CheetahRun, ResetDrawsLegAnglesInJointOrderThenSettlesTwoHundredSteps) {
  // An independent replay of cheetah.py's initialize_episode: one uniform draw per limited joint
  // (bthigh..ffoot, in the XML's degree ranges), 200 zero-control steps, time reset to 0.
  for (std::uint32_t seed : {0u, 1u, 42u, 12345u}) {
    SCOPED_TRACE(seed);
    const auto env = cheetah();
    const TimeStep first = env->reset(seed);

    Physics replay("cheetah.xml");
    replay.reset();
    RandomState random(seed);
    for (const LegJoint& leg : kLegJoints) {
      const int joint = replay.joint_id(leg.name);
      replay.joint_qpos(leg.name) = random.uniform(replay.model()->jnt_range[2 * joint],
                                                   replay.model()->jnt_range[2 * joint + 1]);
    }
    replay.step(200);
    replay.data()->time = 0.0;
    replay.forward_without_actuation();
    std::vector<double> expected(replay.data()->qpos + 1, replay.data()->qpos + 9);
    expected.insert(expected.end(), replay.data()->qvel, replay.data()->qvel + 9);
    EXPECT_EQ(first.state, expected);
    // Exactly six draws were consumed: the generators are in the same place.
    EXPECT_EQ(env->random().serialize(), random.serialize());
  }
}

TEST(CheetahRun, SettledStartsRestOnTheGroundWithinTheJointRanges) {
  const auto env = cheetah();
  const mjModel* m = env->physics().model();
  for (std::uint32_t seed = 0; seed < 50; ++seed) {
    SCOPED_TRACE(seed);
    env->reset(seed);
    const mjData* d = env->physics().data();
    EXPECT_EQ(d->time, 0.0);
    for (int i = 0; i < m->nq; ++i) ASSERT_TRUE(std::isfinite(d->qpos[i]));
    for (const LegJoint& leg : kLegJoints) {
      const int joint = env->physics().joint_id(leg.name);
      const double q = d->qpos[m->jnt_qposadr[joint]];
      // Limits are soft constraints: allow a small violation.
      EXPECT_GE(q, m->jnt_range[2 * joint] - 0.1) << leg.name;
      EXPECT_LE(q, m->jnt_range[2 * joint + 1] + 0.1) << leg.name;
    }
    // The body has come down onto the ground and nearly stopped moving.
    EXPECT_LT(std::abs(d->qpos[1]), 0.7);  // rootz: torso height offset from 0.7 m
    double fastest = 0.0;
    for (int i = 0; i < m->nv; ++i) fastest = std::max(fastest, std::abs(d->qvel[i]));
    EXPECT_LT(fastest, 0.5);
  }
}

TEST(CheetahRun, ObservationIsQposWithoutRootxThenQvel) {
  const auto env = cheetah();
  env->reset(0);
  Physics& physics = env->physics();
  mjData* d = physics.data();
  for (int i = 0; i < 9; ++i) {
    d->qpos[i] = 0.01 * (i + 1);
    d->qvel[i] = -0.1 * (i + 1);
  }
  physics.forward_without_actuation();
  std::vector<double> observed;
  env->task().observation(physics, observed);
  ASSERT_EQ(observed.size(), 17u);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(observed[i], d->qpos[i + 1]);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(observed[8 + i], d->qvel[i]);
}

// Reward of the default pose with the whole body sliding forward at `speed`.
double reward_at_speed(DmcEnv& env, double speed) {
  Physics& physics = env.physics();
  physics.reset();
  physics.joint_qvel("rootx") = speed;
  physics.forward_without_actuation();  // mj_forward computes the subtreelinvel sensor
  EXPECT_NEAR(physics.sensor("torso_subtreelinvel")[0], speed, 1e-12);
  return env.task().reward(physics);
}

TEST(CheetahRun, RewardIsOneAtTenMetresPerSecond) {
  const auto env = cheetah();
  EXPECT_DOUBLE_EQ(reward_at_speed(*env, 10.0), 1.0);
  EXPECT_DOUBLE_EQ(reward_at_speed(*env, 14.0), 1.0);
}

TEST(CheetahRun, RewardIsSpeedOverTenClippedToZeroOne) {
  const auto env = cheetah();
  for (double speed : {-5.0, -0.1, 0.0, 0.5, 2.5, 5.0, 7.3, 9.99}) {
    SCOPED_TRACE(speed);
    EXPECT_NEAR(reward_at_speed(*env, speed), std::clamp(speed / 10.0, 0.0, 1.0), 1e-12);
  }
}

TEST(CheetahRun, RewardFollowsTheCentreOfMassNotTheTorsoFrame) {
  // Pitching about rooty moves the legs' and head's mass even though the torso origin stays put:
  // the subtree velocity, not the torso body's, is what dm_control rewards.
  const auto env = cheetah();
  Physics& physics = env->physics();
  physics.reset();
  physics.joint_qvel("rooty") = 2.0;
  physics.forward_without_actuation();
  const double com_speed = physics.sensor("torso_subtreelinvel")[0];
  EXPECT_GT(std::abs(com_speed), 1e-3);
  EXPECT_NEAR(env->task().reward(physics), std::clamp(com_speed / 10.0, 0.0, 1.0), 1e-12);
}

}  // namespace
}  // namespace skipframe
