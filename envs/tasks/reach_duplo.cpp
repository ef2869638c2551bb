// reach-duplo (dm_control manipulation/reach.py, `reach_duplo_features` / `reach_duplo_vision`).
//
// A 6-joint arm with a 3-finger hand must bring its pinch site within 5 cm of a Duplo brick lying
// on the floor. The episode starts with the fingers half-open at random, the hand pointing down at
// a random spot above the floor (solved by inverse kinematics, rejecting self-collisions) and the
// brick dropped at a random place and heading and left to settle. The arm is our primitive-geom
// model (envs/models/reach_duplo.xml), not Kinova's meshes: docs/tasks.d/reach_duplo.md.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <spdlog/spdlog.h>

#include "envs/inverse_kinematics.h"
#include "envs/task_registry.h"
#include "envs/tolerance.h"

namespace skipframe {
namespace {

constexpr int kArmJoints = 6;
constexpr int kFingers = 3;
const char* const kArmJointNames[kArmJoints] = {"joint_1", "joint_2", "joint_3", "joint_4", "joint_5", "joint_6"};
const char* const kFingerNames[kFingers] = {"finger_1", "finger_2", "finger_3"};

// dm_control's _DUPLO_WORKSPACE (world frame): where the tool centre point and the brick start.
constexpr double kTcpLower[3] = {-0.1, -0.1, 0.2};
constexpr double kTcpUpper[3] = {0.1, 0.1, 0.4};
constexpr double kBrickLower[3] = {-0.1, -0.1, 0.001};  // 1 mm up: not touching the floor yet
constexpr double kBrickUpper[3] = {0.1, 0.1, 0.001};
// manipulators/base.py DOWN_QUATERNION: the pinch site's z axis pointing at the floor.
constexpr double kDownQuaternion[4] = {0.0, 0.70710678118, 0.70710678118, 0.0};
constexpr double kTargetRadius = 0.05;

// ToolCenterPointInitializer and RobotArm.set_site_to_xpos defaults.
constexpr int kMaxTcpSamples = 10;
constexpr int kMaxIkAttempts = 10;
constexpr double kIkRotationWeight = 2.0;
// PropPlacer defaults.
constexpr int kMaxPlacementAttempts = 20;
constexpr double kMaxSettleTime = 2.0;      // seconds of simulation
constexpr double kSettleQvelTolerance = 1e-3;
constexpr double kSettleQaccTolerance = 1e-2;

// Which part of the scene a geom belongs to, for dm_control's "relevant collisions".
enum class Part { Arm, Hand, FreeBody, Fixed };

// Model indices the task reads every step, resolved once per model.
struct Layout {
  const mjModel* model = nullptr;
  int arm_joint[kArmJoints], arm_qpos[kArmJoints], arm_dof[kArmJoints], arm_torque[kArmJoints];
  double arm_low[kArmJoints], arm_high[kArmJoints];  // sampling bounds: range, or [0, 2 pi] if unlimited
  int finger_joint[kFingers], finger_qpos[kFingers], finger_dof[kFingers];
  std::vector<int> finger_actuators;
  std::vector<int> arm_dofs;
  int pinch_site = -1;
  int brick_body = -1, brick_qpos = -1, brick_dof = -1;
  int brick_angular_velocity = -1, brick_linear_velocity = -1, brick_orientation = -1, brick_position = -1;
  std::vector<Part> geom_part;
};

bool is_in_subtree(const mjModel* m, int body, int root) {
  for (; body > 0; body = m->body_parentid[body]) {
    if (body == root) return true;
  }
  return root == 0;
}

Layout make_layout(const Physics& physics) {
  const mjModel* m = physics.model();
  Layout layout;
  layout.model = m;
  for (int i = 0; i < kArmJoints; ++i) {
    const int joint = physics.joint_id(kArmJointNames[i]);
    layout.arm_joint[i] = joint;
    layout.arm_qpos[i] = m->jnt_qposadr[joint];
    layout.arm_dof[i] = m->jnt_dofadr[joint];
    layout.arm_dofs.push_back(m->jnt_dofadr[joint]);
    layout.arm_torque[i] = m->sensor_adr[physics.sensor_id(std::string(kArmJointNames[i]) + "_torque")];
    // RobotArm._get_joint_pos_sampling_bounds: unlimited hinges are sampled in [0, 2 pi].
    layout.arm_low[i] = m->jnt_limited[joint] ? m->jnt_range[2 * joint] : 0.0;
    layout.arm_high[i] = m->jnt_limited[joint] ? m->jnt_range[2 * joint + 1] : 2.0 * M_PI;
  }
  for (int i = 0; i < kFingers; ++i) {
    const int joint = physics.joint_id(kFingerNames[i]);
    layout.finger_joint[i] = joint;
    layout.finger_qpos[i] = m->jnt_qposadr[joint];
    layout.finger_dof[i] = m->jnt_dofadr[joint];
    layout.finger_actuators.push_back(physics.id(mjOBJ_ACTUATOR, kFingerNames[i]));
  }
  layout.pinch_site = physics.site_id("pinchsite");
  layout.brick_body = physics.body_id("duplo");
  const int brick_joint = physics.joint_id("duplo");
  layout.brick_qpos = m->jnt_qposadr[brick_joint];
  layout.brick_dof = m->jnt_dofadr[brick_joint];
  layout.brick_angular_velocity = m->sensor_adr[physics.sensor_id("duplo_angular_velocity")];
  layout.brick_linear_velocity = m->sensor_adr[physics.sensor_id("duplo_linear_velocity")];
  layout.brick_orientation = m->sensor_adr[physics.sensor_id("duplo_orientation")];
  layout.brick_position = m->sensor_adr[physics.sensor_id("duplo_position")];

  const int arm_root = physics.body_id("b_base");
  const int hand_root = physics.body_id("hand");
  for (int g = 0; g < m->ngeom; ++g) {
    const int body = m->geom_bodyid[g];
    const int root = m->body_rootid[body];
    const bool free = m->body_jntnum[root] > 0 && m->jnt_type[m->body_jntadr[root]] == mjJNT_FREE;
    if (body != 0 && is_in_subtree(m, body, hand_root)) layout.geom_part.push_back(Part::Hand);
    else if (body != 0 && is_in_subtree(m, body, arm_root)) layout.geom_part.push_back(Part::Arm);
    else if (free) layout.geom_part.push_back(Part::FreeBody);
    else layout.geom_part.push_back(Part::Fixed);
  }
  return layout;
}

double symlog1p(double x) { return std::copysign(std::log1p(std::fabs(x)), x); }

class ReachDuplo : public Task {
 public:
  ReachDuplo() {
    info_.name = "reach-duplo";
    info_.model_file = "reach_duplo.xml";
    info_.control_timestep = 0.04;  // manipulation's CONTROL_TIMESTEP: 20 physics steps of 2 ms
    info_.episode_steps = 250;      // composer's 10 s time limit
    info_.default_action_repeat = 2;
    info_.camera = "front_close";
    info_.description =
        "bring a 6-joint arm's hand to a Duplo brick (9 actions; primitive-geom arm, scores not "
        "comparable with dm_control's)";
  }

  const TaskInfo& info() const override { return info_; }

  void action_bounds(const Physics& physics, std::vector<double>& low, std::vector<double>& high) const override {
    // DrQ-v2's action_scale wrapper: the agent acts in [-1, 1]; apply_action maps to ctrlrange.
    low.assign(physics.model()->nu, -1.0);
    high.assign(physics.model()->nu, 1.0);
  }

  void apply_action(Physics& physics, const std::vector<double>& action) const override {
    // Linear, unclipped (as action_scale.Wrapper): MuJoCo clamps to ctrlrange itself.
    const mjModel* m = physics.model();
    mjData* d = physics.data();
    for (int i = 0; i < m->nu; ++i) {
      const double low = m->actuator_ctrlrange[2 * i], high = m->actuator_ctrlrange[2 * i + 1];
      d->ctrl[i] = low + (high - low) * (action[i] + 1.0) / 2.0;
    }
  }

  void initialize_episode(Physics& physics, RandomState& random) override {
    const Layout& ids = layout(physics);
    // Composer's order of draws. First Duplo.initialize_episode_mjcf draws the stud radius; with
    // variation 0 the radius is fixed (our brick has no stud fit to vary), but the draw is kept so
    // the generator advances as dm_control's does.
    random.random_sample();
    set_grasp(physics, ids, random.random_sample());
    place_tool_centre_point(physics, ids, random);
    place_and_settle_brick(physics, ids, random);
  }

  void observation(const Physics& physics, std::vector<double>& out) const override {
    // dm_control's features observables, entity by entity (arm, hand, brick), each entity's in
    // alphabetical order as composer lists them.
    const Layout& ids = layout(physics);
    const mjModel* m = physics.model();
    const mjData* d = physics.data();
    for (int i = 0; i < kArmJoints; ++i) {  // arm/joints_pos: (sin, cos) per joint
      out.push_back(std::sin(d->qpos[ids.arm_qpos[i]]));
      out.push_back(std::cos(d->qpos[ids.arm_qpos[i]]));
    }
    for (int i = 0; i < kArmJoints; ++i) {  // arm/joints_torque: 3-axis torque onto the joint axis
      const double* torque = d->sensordata + ids.arm_torque[i];
      const double* axis = m->jnt_axis + 3 * ids.arm_joint[i];
      out.push_back(symlog1p(torque[0] * axis[0] + torque[1] * axis[1] + torque[2] * axis[2]));
    }
    for (int i = 0; i < kArmJoints; ++i) out.push_back(d->qvel[ids.arm_dof[i]]);       // arm/joints_vel
    for (int i = 0; i < kFingers; ++i) out.push_back(d->qpos[ids.finger_qpos[i]]);    // hand/joints_pos
    for (int i = 0; i < kFingers; ++i) out.push_back(d->qvel[ids.finger_dof[i]]);     // hand/joints_vel
    for (int i = 0; i < 3; ++i) out.push_back(d->site_xpos[3 * ids.pinch_site + i]);  // hand/pinch_site_pos
    for (int i = 0; i < 9; ++i) out.push_back(d->site_xmat[9 * ids.pinch_site + i]);  // hand/pinch_site_rmat
    // The brick's pose and velocity (reach_duplo_features; hidden from the vision variant's agent).
    const double* sensors = d->sensordata;
    out.insert(out.end(), sensors + ids.brick_angular_velocity, sensors + ids.brick_angular_velocity + 3);
    out.insert(out.end(), sensors + ids.brick_linear_velocity, sensors + ids.brick_linear_velocity + 3);
    out.insert(out.end(), sensors + ids.brick_orientation, sensors + ids.brick_orientation + 4);
    out.insert(out.end(), sensors + ids.brick_position, sensors + ids.brick_position + 3);
  }

  double reward(const Physics& physics) const override {
    // Distance from the pinch site to the brick's frame (the centre of its underside).
    const Layout& ids = layout(physics);
    const mjData* d = physics.data();
    const double* hand = d->site_xpos + 3 * ids.pinch_site;
    const double* brick = d->xpos + 3 * ids.brick_body;
    const double distance = std::sqrt((hand[0] - brick[0]) * (hand[0] - brick[0]) +
                                      (hand[1] - brick[1]) * (hand[1] - brick[1]) +
                                      (hand[2] - brick[2]) * (hand[2] - brick[2]));
    return tolerance(distance, 0.0, kTargetRadius, kTargetRadius);
  }

 private:
  const Layout& layout(const Physics& physics) const {
    if (layout_.model != physics.model()) layout_ = make_layout(physics);
    return layout_;
  }

  // JacoHand.set_grasp: every finger at the same fraction of its range (0 open, 1 closed), at rest.
  static void set_grasp(Physics& physics, const Layout& ids, double close_factor) {
    const mjModel* m = physics.model();
    mjData* d = physics.data();
    for (int i = 0; i < kFingers; ++i) {
      const double low = m->jnt_range[2 * ids.finger_joint[i]], high = m->jnt_range[2 * ids.finger_joint[i] + 1];
      d->qpos[ids.finger_qpos[i]] = low + (high - low) * close_factor;
    }
    physics.forward_without_actuation();
    for (int actuator : ids.finger_actuators) d->ctrl[actuator] = 0.0;
  }

  // ToolCenterPointInitializer: sample pinch-site targets until one is reachable without the arm
  // touching itself, the hand or anything fixed (the floor).
  static void place_tool_centre_point(Physics& physics, const Layout& ids, RandomState& random) {
    mjData* d = physics.data();
    double initial_qpos[kArmJoints];
    for (int i = 0; i < kArmJoints; ++i) initial_qpos[i] = d->qpos[ids.arm_qpos[i]];
    for (int sample = 0; sample < kMaxTcpSamples; ++sample) {
      double target[3];
      for (int i = 0; i < 3; ++i) target[i] = random.uniform(kTcpLower[i], kTcpUpper[i]);
      if (set_site_to_xpos(physics, ids, random, target)) {
        mj_forward(physics.model(), d);  // contacts of the solved pose
        if (!has_relevant_collisions(physics, ids)) return;
      }
      for (int i = 0; i < kArmJoints; ++i) d->qpos[ids.arm_qpos[i]] = initial_qpos[i];
    }
    throw std::runtime_error("reach-duplo: no collision-free arm pose for " + std::to_string(kMaxTcpSamples) +
                             " sampled hand targets with up to " + std::to_string(kMaxIkAttempts) +
                             " inverse-kinematics attempts each");
  }

  // RobotArm.set_site_to_xpos: IK from the current joints, then from random joints, until the pose
  // is reached with every joint inside its limits (angles wrapped into the sampling bounds).
  static bool set_site_to_xpos(Physics& physics, const Layout& ids, RandomState& random, const double target[3]) {
    const mjModel* m = physics.model();
    mjData* d = physics.data();
    InverseKinematicsOptions options;
    options.rotation_weight = kIkRotationWeight;
    bool success = false;
    for (int attempt = 0; attempt < kMaxIkAttempts; ++attempt) {
      success = solve_site_pose(m, d, ids.pinch_site, target, kDownQuaternion, ids.arm_dofs, options).success;
      if (success) {
        for (int i = 0; i < kArmJoints; ++i) {
          double& q = d->qpos[ids.arm_qpos[i]];
          while (q >= ids.arm_high[i]) q -= 2.0 * M_PI;
          while (q < ids.arm_low[i]) {
            q += 2.0 * M_PI;
            if (q > ids.arm_high[i]) {
              success = false;
              break;
            }
          }
        }
      }
      if (success) break;
      // As dm_control, a failed last attempt still re-randomises (and so still draws).
      for (int i = 0; i < kArmJoints; ++i) d->qpos[ids.arm_qpos[i]] = random.uniform(ids.arm_low[i], ids.arm_high[i]);
    }
    return success;
  }

  static bool has_relevant_collisions(const Physics& physics, const Layout& ids) {
    const mjData* d = physics.data();
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& contact = d->contact[c];
      if (contact.dist > 0) continue;  // within margin but not touching
      const Part a = ids.geom_part[contact.geom1], b = ids.geom_part[contact.geom2];
      const bool robot_a = a == Part::Arm || a == Part::Hand, robot_b = b == Part::Arm || b == Part::Hand;
      // Arm-arm and arm-hand (not hand-hand), and the robot against anything fixed.
      if ((a == Part::Arm && robot_b) || (b == Part::Arm && robot_a)) return true;
      if ((robot_a && b == Part::Fixed) || (robot_b && a == Part::Fixed)) return true;
    }
    return false;
  }

  // PropPlacer with settle_physics: drop the brick at a random spot and heading, rejecting poses
  // that touch anything, then let only the brick move until it rests. Time is restored after.
  static void place_and_settle_brick(Physics& physics, const Layout& ids, RandomState& random) {
    const mjModel* m = physics.model();
    mjData* d = physics.data();
    bool placed = false;
    for (int attempt = 0; attempt < kMaxPlacementAttempts && !placed; ++attempt) {
      double* pose = d->qpos + ids.brick_qpos;
      for (int i = 0; i < 3; ++i) pose[i] = random.uniform(kBrickLower[i], kBrickUpper[i]);
      const double yaw = random.uniform(-M_PI, M_PI);  // workspaces.uniform_z_rotation
      pose[3] = std::cos(yaw / 2.0);
      pose[4] = 0.0;
      pose[5] = 0.0;
      pose[6] = std::sin(yaw / 2.0);
      mj_forward(m, d);
      placed = !touches_brick(physics, ids);
    }
    if (!placed) {
      throw std::runtime_error("reach-duplo: no contact-free brick pose in " + std::to_string(kMaxPlacementAttempts) +
                               " attempts");
    }
    // JointStaticIsolator: the arm and fingers are put back after every step, so only the brick
    // moves. A brick still moving after 2 s is only logged, as dm_control does by default.
    const std::vector<double> held_qpos(d->qpos, d->qpos + m->nq), held_qvel(d->qvel, d->qvel + m->nv);
    const double start_time = d->time;
    bool settled = false;
    double max_qvel = 0.0, max_qacc = 0.0;
    while (!settled && d->time - start_time < kMaxSettleTime) {
      physics.step(1);
      for (int i = 0; i < kArmJoints; ++i) {
        d->qpos[ids.arm_qpos[i]] = held_qpos[ids.arm_qpos[i]];
        d->qvel[ids.arm_dof[i]] = held_qvel[ids.arm_dof[i]];
      }
      for (int i = 0; i < kFingers; ++i) {
        d->qpos[ids.finger_qpos[i]] = held_qpos[ids.finger_qpos[i]];
        d->qvel[ids.finger_dof[i]] = held_qvel[ids.finger_dof[i]];
      }
      max_qvel = max_qacc = 0.0;
      for (int i = 0; i < 6; ++i) {
        max_qvel = std::max(max_qvel, std::fabs(d->qvel[ids.brick_dof + i]));
        max_qacc = std::max(max_qacc, std::fabs(d->qacc[ids.brick_dof + i]));
      }
      settled = max_qvel < kSettleQvelTolerance && max_qacc < kSettleQaccTolerance;
    }
    if (!settled) {
      spdlog::warn("reach-duplo: the brick did not settle in {} s (|qvel| {:.3g}, |qacc| {:.3g})", kMaxSettleTime,
                   max_qvel, max_qacc);
    }
    d->time = start_time;
  }

  static bool touches_brick(const Physics& physics, const Layout& ids) {
    const mjModel* m = physics.model();
    const mjData* d = physics.data();
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& contact = d->contact[c];
      if (contact.dist > 0) continue;
      if (m->geom_bodyid[contact.geom1] == ids.brick_body || m->geom_bodyid[contact.geom2] == ids.brick_body) {
        return true;
      }
    }
    return false;
  }

  TaskInfo info_;
  mutable Layout layout_;  // resolved on first use: a Task is made before its Physics
};

}  // namespace

static const TaskRegistration registration{"reach-duplo", [] { return std::make_unique<ReachDuplo>(); }, 80};

}  // namespace skipframe
