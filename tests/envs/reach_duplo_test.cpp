// reach-duplo against dm_control's manipulation reach task (reach.py, kinova/jaco_arm.py and
// jaco_hand.py, props/duplo): spec, model and actuator facts, the [-1, 1] action rescaling, the
// inverse-kinematics solver, the randomised start, the reward on constructed states, and seeding.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "envs/dmc_env.h"
#include "envs/inverse_kinematics.h"

namespace skipframe {
namespace {

constexpr const char* kTask = "reach-duplo";
const char* const kArmJoints[] = {"joint_1", "joint_2", "joint_3", "joint_4", "joint_5", "joint_6"};
const char* const kFingers[] = {"finger_1", "finger_2", "finger_3"};
const double kDownQuaternion[4] = {0.0, 0.70710678118, 0.70710678118, 0.0};

double distance(const double* a, const double* b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

std::vector<int> arm_dofs(const Physics& physics) {
  std::vector<int> dofs;
  for (const char* joint : kArmJoints) dofs.push_back(physics.model()->jnt_dofadr[physics.joint_id(joint)]);
  return dofs;
}

TEST(ReachDuplo, SpecMatchesDmControl) {
  const auto env = make_env(kTask, EnvOptions{});
  const EnvSpec& spec = env->spec();
  EXPECT_EQ(spec.action_dim, 9);  // 6 arm joints, 3 fingers
  EXPECT_EQ(spec.action_low, std::vector<double>(9, -1.0));
  EXPECT_EQ(spec.action_high, std::vector<double>(9, 1.0));
  // Features observables: arm 12 + 6 + 6, hand 3 + 3 + 3 + 9, brick 3 + 3 + 4 + 3.
  EXPECT_EQ(spec.state_dim, 55);
  EXPECT_DOUBLE_EQ(spec.physics_timestep, 0.002);
  EXPECT_EQ(spec.n_sub_steps, 20);
  EXPECT_DOUBLE_EQ(spec.control_timestep, 0.04);
  EXPECT_EQ(spec.episode_steps, 250);
  EXPECT_EQ(spec.default_action_repeat, 2);
  EXPECT_EQ(spec.camera, "front_close");
}

TEST(ReachDuplo, EpisodeIsExactly250ControlSteps) {
  const auto env = make_env(kTask, EnvOptions{});
  env->reset(0);
  EXPECT_EQ(env->physics().time(), 0.0);
  const std::vector<double> zero(9, 0.0);
  for (int step = 1; step < 250; ++step) ASSERT_FALSE(env->step(zero).last()) << "step " << step;
  const TimeStep last = env->step(zero);
  EXPECT_TRUE(last.last());
  EXPECT_EQ(last.discount, 1.0);
  EXPECT_NEAR(env->physics().time(), 10.0, 1e-9);  // composer's 10 s time limit
  EXPECT_ANY_THROW(env->step(zero));
}

TEST(ReachDuplo, ModelFacts) {
  const auto env = make_env(kTask, EnvOptions{});
  const Physics& physics = env->physics();
  const mjModel* m = physics.model();
  EXPECT_EQ(m->opt.cone, mjCONE_ELLIPTIC);
  EXPECT_EQ(m->opt.noslip_iterations, 5);
  EXPECT_EQ(m->opt.integrator, mjINT_EULER);
  // 6 arm hinges, 3 finger hinges, the brick's free joint.
  ASSERT_EQ(m->njnt, 10);
  EXPECT_EQ(m->nq, 16);
  EXPECT_EQ(m->nv, 15);
  EXPECT_EQ(m->jnt_type[physics.joint_id("duplo")], mjJNT_FREE);
  // The arm stands at ARM_OFFSET.
  const int base = physics.body_id("b_base");
  EXPECT_EQ(m->body_pos[3 * base + 0], 0.0);
  EXPECT_EQ(m->body_pos[3 * base + 1], 0.4);
  EXPECT_EQ(m->body_pos[3 * base + 2], 0.0);
  // Kinova's joint limits: joints 2 and 3 limited, the others continuous; fingers 0.15-1.35.
  for (const char* name : kArmJoints) {
    const int joint = physics.joint_id(name);
    const bool limited = std::string(name) == "joint_2" || std::string(name) == "joint_3";
    EXPECT_EQ(m->jnt_limited[joint] != 0, limited) << name;
  }
  EXPECT_NEAR(m->jnt_range[2 * physics.joint_id("joint_2")], 0.820305, 1e-12);
  EXPECT_NEAR(m->jnt_range[2 * physics.joint_id("joint_2") + 1], 5.462881, 1e-12);
  EXPECT_NEAR(m->jnt_range[2 * physics.joint_id("joint_3")], 0.331613, 1e-12);
  EXPECT_NEAR(m->jnt_range[2 * physics.joint_id("joint_3") + 1], 5.951573, 1e-12);
  for (const char* name : kFingers) {
    const int joint = physics.joint_id(name);
    EXPECT_TRUE(m->jnt_limited[joint]) << name;
    EXPECT_DOUBLE_EQ(m->jnt_range[2 * joint], 0.15) << name;
    EXPECT_DOUBLE_EQ(m->jnt_range[2 * joint + 1], 1.35) << name;
  }
  // Kinova's link masses (the hand's main body and six finger links included).
  EXPECT_NEAR(m->body_mass[physics.body_id("b_2")], 1.16915, 1e-12);
  EXPECT_NEAR(m->body_mass[physics.body_id("hand")], 0.54719, 1e-12);
  // dm_control's brick: 12.3 g, 2x4 Duplo footprint.
  EXPECT_NEAR(m->body_mass[physics.body_id("duplo")], 0.01228742, 1e-9);
  const int shell = physics.geom_id("duplo_shell");
  EXPECT_NEAR(2 * m->geom_size[3 * shell + 0], 0.0318, 1e-12);
  EXPECT_NEAR(2 * m->geom_size[3 * shell + 1], 0.0636, 1e-12);
  // The front_close camera of manipulation/shared/cameras.py.
  const int camera = physics.id(mjOBJ_CAMERA, "front_close");
  EXPECT_NEAR(m->cam_pos[3 * camera + 0], 0.0, 1e-12);
  EXPECT_NEAR(m->cam_pos[3 * camera + 1], -0.6, 1e-12);
  EXPECT_NEAR(m->cam_pos[3 * camera + 2], 0.75, 1e-12);
  double camera_axes[9];
  mju_quat2Mat(camera_axes, m->cam_quat + 4 * camera);  // columns: camera x, y, z in the world
  const double y_norm = std::sqrt(0.7 * 0.7 + 0.75 * 0.75);
  EXPECT_NEAR(camera_axes[0], 1.0, 1e-9);
  EXPECT_NEAR(camera_axes[4], 0.7 / y_norm, 1e-9);
  EXPECT_NEAR(camera_axes[7], 0.75 / y_norm, 1e-9);
}

TEST(ReachDuplo, ActuatorsAreDmControlsVelocityServos) {
  const auto env = make_env(kTask, EnvOptions{});
  const Physics& physics = env->physics();
  const mjModel* m = physics.model();
  ASSERT_EQ(m->nu, 9);
  struct Expected {
    const char* joint;
    double kv, max_velocity, max_force;
  };
  const double large = 36.0 * M_PI / 180.0, small = 48.0 * M_PI / 180.0;
  const Expected expected[] = {{"joint_1", 500, large, 30.5}, {"joint_2", 500, large, 30.5}, {"joint_3", 500, large, 30.5},
                               {"joint_4", 500, small, 6.8},  {"joint_5", 500, small, 6.8},  {"joint_6", 500, small, 6.8},
                               {"finger_1", 10, 5.0, 1.0},    {"finger_2", 10, 5.0, 1.0},    {"finger_3", 10, 5.0, 1.0}};
  for (int i = 0; i < 9; ++i) {
    SCOPED_TRACE(expected[i].joint);
    EXPECT_EQ(m->actuator_trntype[i], mjTRN_JOINT);
    EXPECT_EQ(m->actuator_trnid[2 * i], physics.joint_id(expected[i].joint));
    // velocity actuator: force = kv * ctrl - kv * qvel
    EXPECT_EQ(m->actuator_gaintype[i], mjGAIN_FIXED);
    EXPECT_EQ(m->actuator_biastype[i], mjBIAS_AFFINE);
    EXPECT_DOUBLE_EQ(m->actuator_gainprm[mjNGAIN * i], expected[i].kv);
    EXPECT_DOUBLE_EQ(m->actuator_biasprm[mjNBIAS * i + 1], 0.0);
    EXPECT_DOUBLE_EQ(m->actuator_biasprm[mjNBIAS * i + 2], -expected[i].kv);
    EXPECT_TRUE(m->actuator_ctrllimited[i]);
    EXPECT_NEAR(m->actuator_ctrlrange[2 * i], -expected[i].max_velocity, 1e-12);
    EXPECT_NEAR(m->actuator_ctrlrange[2 * i + 1], expected[i].max_velocity, 1e-12);
    EXPECT_TRUE(m->actuator_forcelimited[i]);
    EXPECT_DOUBLE_EQ(m->actuator_forcerange[2 * i], -expected[i].max_force);
    EXPECT_DOUBLE_EQ(m->actuator_forcerange[2 * i + 1], expected[i].max_force);
  }
}

TEST(ReachDuplo, ActionsInMinusOneToOneMapLinearlyOntoCtrlrange) {
  const auto env = make_env(kTask, EnvOptions{});
  env->reset(0);
  Physics& physics = env->physics();
  const mjModel* m = physics.model();
  const mjData* d = physics.data();
  const Task& task = env->task();
  task.apply_action(physics, std::vector<double>(9, 1.0));
  for (int i = 0; i < 9; ++i) EXPECT_DOUBLE_EQ(d->ctrl[i], m->actuator_ctrlrange[2 * i + 1]) << i;
  task.apply_action(physics, std::vector<double>(9, -1.0));
  for (int i = 0; i < 9; ++i) EXPECT_DOUBLE_EQ(d->ctrl[i], m->actuator_ctrlrange[2 * i]) << i;
  task.apply_action(physics, std::vector<double>(9, 0.0));
  for (int i = 0; i < 9; ++i) EXPECT_DOUBLE_EQ(d->ctrl[i], 0.0) << i;
  task.apply_action(physics, std::vector<double>(9, 0.5));
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(d->ctrl[i], 0.5 * m->actuator_ctrlrange[2 * i + 1], 1e-15) << i;
  // Like DrQ-v2's action_scale wrapper it does not clip; MuJoCo clamps inside the force.
  task.apply_action(physics, std::vector<double>(9, 3.0));
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(d->ctrl[i], 3.0 * m->actuator_ctrlrange[2 * i + 1], 1e-12) << i;
}

TEST(ReachDuplo, FullActionDrivesTheJointsAtTheirVelocityLimit) {
  // A velocity servo at kv 500 reaches its commanded speed within a control step.
  const auto env = make_env(kTask, EnvOptions{});
  env->reset(0);
  std::vector<double> action(9, 0.0);
  action[0] = 1.0;  // joint 1 at +36 deg/s, everything else held
  for (int i = 0; i < 3; ++i) env->step(action);
  const Physics& physics = env->physics();
  EXPECT_NEAR(physics.data()->qvel[physics.model()->jnt_dofadr[physics.joint_id("joint_1")]], 36.0 * M_PI / 180.0,
              0.02);
}

TEST(ReachDuplo, InverseKinematicsReachesRandomTargetsInTheBox) {
  const auto env = make_env(kTask, EnvOptions{});
  env->reset(0);
  Physics& physics = env->physics();
  const mjModel* m = physics.model();
  mjData* d = physics.data();
  const int site = physics.site_id("pinchsite");
  const std::vector<int> dofs = arm_dofs(physics);
  const std::vector<double> start(d->qpos, d->qpos + m->nq);
  RandomState random(123);
  InverseKinematicsOptions options;
  options.rotation_weight = 2.0;
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE(trial);
    std::copy(start.begin(), start.end(), d->qpos);
    const double target[3] = {random.uniform(-0.1, 0.1), random.uniform(-0.1, 0.1), random.uniform(0.2, 0.4)};
    const InverseKinematicsResult result = solve_site_pose(m, d, site, target, kDownQuaternion, dofs, options);
    ASSERT_TRUE(result.success) << "error " << result.error_norm << " after " << result.steps << " steps";
    EXPECT_LT(result.error_norm, 1e-14);
    // Independent check through the full forward pass.
    mj_forward(m, d);
    EXPECT_LT(distance(d->site_xpos + 3 * site, target), 1e-9);
    const double* rotation = d->site_xmat + 9 * site;  // z axis down, x and y swapped
    EXPECT_NEAR(rotation[8], -1.0, 1e-9);
    EXPECT_NEAR(rotation[1], 1.0, 1e-9);
    EXPECT_NEAR(rotation[3], 1.0, 1e-9);
    // Only the arm moved: the fingers and the brick keep their coordinates.
    for (int i = 6; i < m->nq; ++i) EXPECT_EQ(d->qpos[i], start[i]) << "qpos " << i;
  }
}

TEST(ReachDuplo, InverseKinematicsReportsAnUnreachableTarget) {
  const auto env = make_env(kTask, EnvOptions{});
  env->reset(0);
  Physics& physics = env->physics();
  const double far_away[3] = {0.0, -2.0, 0.3};  // beyond the arm's ~0.9 m reach
  const InverseKinematicsResult result = solve_site_pose(physics.model(), physics.data(), physics.site_id("pinchsite"),
                                                         far_away, kDownQuaternion, arm_dofs(physics));
  EXPECT_FALSE(result.success);
  EXPECT_GT(result.error_norm, 1.0);
}

TEST(ReachDuplo, StartHasTheHandDownInTheBoxAndTheBrickSettledOnTheFloor) {
  const auto env = make_env(kTask, EnvOptions{});
  int hand_on_first_target = 0;
  for (std::uint32_t seed = 0; seed < 10; ++seed) {
    SCOPED_TRACE(seed);
    env->reset(seed);
    const Physics& physics = env->physics();
    const mjModel* m = physics.model();
    const mjData* d = physics.data();
    EXPECT_EQ(d->time, 0.0);
    // Replay dm_control's first draws: stud radius, grasp, then the first hand target.
    RandomState replay(seed);
    replay.random_sample();
    const double close_factor = replay.random_sample();
    const double first_target[3] = {replay.uniform(-0.1, 0.1), replay.uniform(-0.1, 0.1), replay.uniform(0.2, 0.4)};
    for (const char* finger : kFingers) {
      EXPECT_DOUBLE_EQ(d->qpos[m->jnt_qposadr[physics.joint_id(finger)]], 0.15 + 1.2 * close_factor) << finger;
    }
    // The pinch site sits on a sampled target (the first, unless it was rejected), pointing down.
    const int site = physics.site_id("pinchsite");
    const double* pinch = d->site_xpos + 3 * site;
    if (distance(pinch, first_target) < 1e-9) ++hand_on_first_target;
    EXPECT_LE(std::fabs(pinch[0]), 0.1 + 1e-9);
    EXPECT_LE(std::fabs(pinch[1]), 0.1 + 1e-9);
    EXPECT_GE(pinch[2], 0.2 - 1e-9);
    EXPECT_LE(pinch[2], 0.4 + 1e-9);
    EXPECT_NEAR(d->site_xmat[9 * site + 8], -1.0, 1e-9);
    // Arm joints inside their sampling bounds, everything but the brick at rest.
    for (const char* name : kArmJoints) {
      const int joint = physics.joint_id(name);
      const double q = d->qpos[m->jnt_qposadr[joint]];
      const double low = m->jnt_limited[joint] ? m->jnt_range[2 * joint] : 0.0;
      const double high = m->jnt_limited[joint] ? m->jnt_range[2 * joint + 1] : 2 * M_PI;
      EXPECT_GE(q, low) << name;
      EXPECT_LE(q, high) << name;
    }
    for (int i = 0; i < 9; ++i) EXPECT_EQ(d->qvel[i], 0.0) << "dof " << i;
    // The brick lies on the floor and nothing else touches, except fingertips pressed together
    // by a closed grasp (dm_control's rejection ignores hand-hand contacts too): no arm contact.
    const int brick = physics.body_id("duplo");
    const int ground = physics.geom_id("ground");
    EXPECT_GT(d->ncon, 0);
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& contact = d->contact[c];
      const int body1 = m->geom_bodyid[contact.geom1], body2 = m->geom_bodyid[contact.geom2];
      const bool brick_on_floor = (body1 == brick && contact.geom2 == ground) ||
                                  (body2 == brick && contact.geom1 == ground);
      const bool finger_on_finger = std::string(mj_id2name(m, mjOBJ_BODY, body1)).rfind("b_finger", 0) == 0 &&
                                    std::string(mj_id2name(m, mjOBJ_BODY, body2)).rfind("b_finger", 0) == 0;
      EXPECT_TRUE(brick_on_floor || finger_on_finger)
          << mj_id2name(m, mjOBJ_GEOM, contact.geom1) << " touches " << mj_id2name(m, mjOBJ_GEOM, contact.geom2);
    }
    // The brick lies flat on the floor inside the placement box, at rest.
    const double* brick_pos = d->xpos + 3 * brick;
    EXPECT_LE(std::fabs(brick_pos[0]), 0.1 + 1e-3);
    EXPECT_LE(std::fabs(brick_pos[1]), 0.1 + 1e-3);
    EXPECT_NEAR(brick_pos[2], 0.0, 1e-3);
    EXPECT_NEAR(d->xmat[9 * brick + 8], 1.0, 1e-6);  // upright: only its heading is random
    const int brick_dof = m->jnt_dofadr[physics.joint_id("duplo")];
    for (int i = 0; i < 6; ++i) EXPECT_LT(std::fabs(d->qvel[brick_dof + i]), 1e-3) << "brick dof " << i;
  }
  EXPECT_GE(hand_on_first_target, 8);
}

TEST(ReachDuplo, ObservationFollowsDmControlsFeatureLayout) {
  const auto env = make_env(kTask, EnvOptions{});
  const TimeStep first = env->reset(5);
  const Physics& physics = env->physics();
  const mjModel* m = physics.model();
  const mjData* d = physics.data();
  const std::vector<double>& state = first.state;
  ASSERT_EQ(state.size(), 55u);
  for (int i = 0; i < 6; ++i) {  // arm/joints_pos as (sin, cos) pairs
    const double q = d->qpos[m->jnt_qposadr[physics.joint_id(kArmJoints[i])]];
    EXPECT_DOUBLE_EQ(state[2 * i], std::sin(q));
    EXPECT_DOUBLE_EQ(state[2 * i + 1], std::cos(q));
  }
  for (int i = 0; i < 6; ++i) {  // arm/joints_torque, symlog1p of the torque about the joint axis
    const double* torque = physics.sensor(std::string(kArmJoints[i]) + "_torque");
    const double about_axis = torque[2];  // every arm joint turns about its body's z axis
    EXPECT_NEAR(state[12 + i], std::copysign(std::log1p(std::fabs(about_axis)), about_axis), 1e-12);
  }
  for (int i = 0; i < 6; ++i) EXPECT_EQ(state[18 + i], 0.0);  // arm/joints_vel: at rest
  for (int i = 0; i < 3; ++i) {                               // hand/joints_pos and joints_vel
    EXPECT_EQ(state[24 + i], d->qpos[m->jnt_qposadr[physics.joint_id(kFingers[i])]]);
    EXPECT_EQ(state[27 + i], 0.0);
  }
  const int site = physics.site_id("pinchsite");
  for (int i = 0; i < 3; ++i) EXPECT_EQ(state[30 + i], d->site_xpos[3 * site + i]);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(state[33 + i], d->site_xmat[9 * site + i]);
  // Brick: angular velocity, linear velocity, orientation, position (of its bounding-box centre).
  for (int i = 0; i < 6; ++i) EXPECT_LT(std::fabs(state[42 + i]), 1e-3);
  const double norm = std::sqrt(state[48] * state[48] + state[49] * state[49] + state[50] * state[50] + state[51] * state[51]);
  EXPECT_NEAR(norm, 1.0, 1e-9);
  const double* brick = d->xpos + 3 * physics.body_id("duplo");
  EXPECT_NEAR(state[52], brick[0], 1e-9);
  EXPECT_NEAR(state[53], brick[1], 1e-9);
  EXPECT_NEAR(state[54], brick[2] + 0.0119, 1e-6);
}

TEST(ReachDuplo, RewardIsGaussianToleranceOnPinchToBrickDistance) {
  const auto env = make_env(kTask, EnvOptions{});
  env->reset(0);
  Physics& physics = env->physics();
  const mjModel* m = physics.model();
  mjData* d = physics.data();
  const int site = physics.site_id("pinchsite");
  const int brick_qpos = m->jnt_qposadr[physics.joint_id("duplo")];
  const double pinch[3] = {d->site_xpos[3 * site], d->site_xpos[3 * site + 1], d->site_xpos[3 * site + 2]};
  auto reward_with_brick_below_pinch_by = [&](double gap) {
    d->qpos[brick_qpos + 0] = pinch[0];
    d->qpos[brick_qpos + 1] = pinch[1];
    d->qpos[brick_qpos + 2] = pinch[2] - gap;
    physics.forward_without_actuation();
    return env->task().reward(physics);
  };
  EXPECT_DOUBLE_EQ(reward_with_brick_below_pinch_by(0.0), 1.0);
  EXPECT_DOUBLE_EQ(reward_with_brick_below_pinch_by(0.05), 1.0);  // the bound is inclusive
  EXPECT_NEAR(reward_with_brick_below_pinch_by(0.075), std::pow(0.1, 0.25), 1e-12);
  EXPECT_NEAR(reward_with_brick_below_pinch_by(0.1), 0.1, 1e-12);  // value at the margin
  EXPECT_LT(reward_with_brick_below_pinch_by(1.0), 1e-100);
  // At the start the hand is at least 20 cm above the floor: no reward for free.
  env->reset(0);
  EXPECT_LT(env->task().reward(physics), 0.1);
}

TEST(ReachDuplo, SameSeedGivesTheSameStart) {
  const auto a = make_env(kTask, EnvOptions{});
  const auto b = make_env(kTask, EnvOptions{});
  EXPECT_EQ(a->reset(11).state, b->reset(11).state);
  const mjData* da = a->physics().data();
  const mjData* db = b->physics().data();
  EXPECT_EQ(std::vector<double>(da->qpos, da->qpos + 16), std::vector<double>(db->qpos, db->qpos + 16));
  std::set<std::vector<double>> starts;
  for (std::uint32_t seed = 0; seed < 5; ++seed) starts.insert(a->reset(seed).state);
  EXPECT_EQ(starts.size(), 5u);
}

TEST(ReachDuplo, UnplaceableArmIsAClearError) {
  // Make every arm pose collide (a base column through the upper arm): the rejection sampler gives
  // up after its bounded tries with a message rather than looping or starting in a collision.
  const auto env = make_env(kTask, EnvOptions{});
  mjModel* m = env->physics().model();
  const int base = env->physics().geom_id("base");
  m->geom_size[3 * base + 1] = 0.5;
  m->geom_rbound[base] = 0.6;
  try {
    env->reset(0);
    FAIL() << "reset succeeded with a colliding arm";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("no collision-free arm pose"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace skipframe
