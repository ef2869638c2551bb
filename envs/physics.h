#pragma once
// One MuJoCo model and its data, stepped the way dm_control 1.0.7 steps them.
//
// Each Physics owns its own mjModel: tasks mutate the model (reacher resizes its target, finger
// hides sites), so two environments must never share one.
#include <mujoco/mujoco.h>

#include <string>
#include <vector>

namespace skipframe {

// Full simulator state for exact restore: time, qpos, qvel, act, and warm-start accelerations.
struct PhysicsState {
  double time = 0.0;
  std::vector<double> qpos, qvel, act, qacc_warmstart, ctrl;
};

class Physics {
 public:
  // model_file: a path relative to the shipped model folder (envs/models), or an absolute path.
  explicit Physics(const std::string& model_file);
  ~Physics();
  Physics(const Physics&) = delete;
  Physics& operator=(const Physics&) = delete;

  mjModel* model() { return model_; }
  const mjModel* model() const { return model_; }
  mjData* data() { return data_; }
  const mjData* data() const { return data_; }

  // dm_control's reset_context: mj_resetData, then mj_forward with actuation disabled.
  void reset();
  // dm_control's after_reset / forward with actuation disabled (also used inside rejection loops).
  void forward_without_actuation();
  // dm_control's Physics.step(n): mj_step2 + (n-1) mj_step, or n mj_step for RK4, then mj_step1,
  // so positions, velocities and pos/vel sensors describe the new state.
  void step(int n_sub_steps);
  // Copies the action into ctrl unclipped (MuJoCo clamps to ctrlrange inside the force computation).
  void set_control(const double* action);

  PhysicsState state() const;

  // The same state as one flat vector, as stored with every env step (TimeStep::physics):
  // [time, qpos (nq), qvel (nv), act (na), qacc_warmstart (nv)]. With the warm start included,
  // restoring it and stepping gives bit for bit the steps that followed the saved one. Its qpos
  // is the one the last step() or set_flat_state() had before its closing mj_step1: that stage
  // normalises free and ball joint quaternions in qpos in place, and normalising a quaternion
  // that is already normalised can change its last bits, which contacts then grow (reach-duplo's
  // brick). Restored, such a qpos is normalised once, to the same bits as in the original step.
  // Once anything else has changed qpos (a task's reset, set_state), it is qpos as it stands.
  int flat_state_size() const { return 1 + model_->nq + 2 * model_->nv + model_->na; }
  void flat_state(std::vector<double>& out) const;
  // Restores a flat state (flat_state_size() values) and recomputes the position and velocity
  // stages (mj_step1), as step() leaves them.
  void set_flat_state(const double* flat);
  // Restores a state saved by state() and recomputes derived quantities (mj_forward).
  void set_state(const PhysicsState& state);

  // Name look-ups; each throws a MujocoError naming the missing element.
  int id(mjtObj type, const std::string& name) const;
  int joint_id(const std::string& name) const { return id(mjOBJ_JOINT, name); }
  int body_id(const std::string& name) const { return id(mjOBJ_BODY, name); }
  int geom_id(const std::string& name) const { return id(mjOBJ_GEOM, name); }
  int site_id(const std::string& name) const { return id(mjOBJ_SITE, name); }
  int sensor_id(const std::string& name) const { return id(mjOBJ_SENSOR, name); }

  double& joint_qpos(const std::string& name);   // first qpos coordinate of the joint
  double& joint_qvel(const std::string& name);   // first dof of the joint
  const double* sensor(const std::string& name) const;  // the sensor's first value

  double time() const { return data_->time; }
  // Absolute path of a file in the shipped model folder.
  static std::string model_path(const std::string& model_file);

 private:
  // mj_step1, keeping qpos as it was before and after it (see flat_state).
  void recompute_position_and_velocity();

  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  std::vector<double> qpos_before_step1_, qpos_after_step1_;
};

}  // namespace skipframe
