#include "envs/physics.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "envs/mujoco_errors.h"

namespace skipframe {

std::string Physics::model_path(const std::string& model_file) {
  if (std::filesystem::path(model_file).is_absolute()) return model_file;
  // SKIPFRAME_MODEL_DIR overrides the source-tree location, e.g. for an installed copy.
  const char* override_dir = std::getenv("SKIPFRAME_MODEL_DIR");
  const std::filesystem::path dir = override_dir != nullptr ? override_dir : SKIPFRAME_MODEL_DIR;
  return (dir / model_file).string();
}

Physics::Physics(const std::string& model_file) {
  install_mujoco_error_handlers();
  const std::string path = model_path(model_file);
  if (!std::filesystem::exists(path)) throw MujocoError("model file not found: " + path);
  char error[1000] = "";
  model_ = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  if (model_ == nullptr) throw MujocoError("cannot load " + path + ": " + error);
  data_ = mj_makeData(model_);
  if (data_ == nullptr) {
    mj_deleteModel(model_);
    throw MujocoError("cannot allocate data for " + path);
  }
}

Physics::~Physics() {
  if (data_ != nullptr) mj_deleteData(data_);
  if (model_ != nullptr) mj_deleteModel(model_);
}

void Physics::reset() {
  mj_resetData(model_, data_);
  forward_without_actuation();
}

void Physics::forward_without_actuation() {
  const int saved_flags = model_->opt.disableflags;
  model_->opt.disableflags |= mjDSBL_ACTUATION;
  mj_forward(model_, data_);
  model_->opt.disableflags = saved_flags;
}

void Physics::step(int n_sub_steps) {
  if (model_->opt.integrator != mjINT_RK4) {
    // The mj_step1 half of this step is the one done at the end of the previous step (or reset).
    mj_step2(model_, data_);
    for (int i = 1; i < n_sub_steps; ++i) mj_step(model_, data_);
  } else {
    for (int i = 0; i < n_sub_steps; ++i) mj_step(model_, data_);
  }
  recompute_position_and_velocity();
}

void Physics::recompute_position_and_velocity() {
  qpos_before_step1_.assign(data_->qpos, data_->qpos + model_->nq);
  mj_step1(model_, data_);
  qpos_after_step1_.assign(data_->qpos, data_->qpos + model_->nq);
}

void Physics::set_control(const double* action) {
  for (int i = 0; i < model_->nu; ++i) data_->ctrl[i] = action[i];
}

PhysicsState Physics::state() const {
  PhysicsState s;
  s.time = data_->time;
  s.qpos.assign(data_->qpos, data_->qpos + model_->nq);
  s.qvel.assign(data_->qvel, data_->qvel + model_->nv);
  s.act.assign(data_->act, data_->act + model_->na);
  s.qacc_warmstart.assign(data_->qacc_warmstart, data_->qacc_warmstart + model_->nv);
  s.ctrl.assign(data_->ctrl, data_->ctrl + model_->nu);
  return s;
}

void Physics::set_state(const PhysicsState& s) {
  if (static_cast<int>(s.qpos.size()) != model_->nq || static_cast<int>(s.qvel.size()) != model_->nv ||
      static_cast<int>(s.act.size()) != model_->na) {
    throw MujocoError("physics state does not match the model's dimensions");
  }
  data_->time = s.time;
  std::copy(s.qpos.begin(), s.qpos.end(), data_->qpos);
  std::copy(s.qvel.begin(), s.qvel.end(), data_->qvel);
  std::copy(s.act.begin(), s.act.end(), data_->act);
  if (static_cast<int>(s.qacc_warmstart.size()) == model_->nv) {
    std::copy(s.qacc_warmstart.begin(), s.qacc_warmstart.end(), data_->qacc_warmstart);
  }
  if (static_cast<int>(s.ctrl.size()) == model_->nu) std::copy(s.ctrl.begin(), s.ctrl.end(), data_->ctrl);
  mj_forward(model_, data_);
}

void Physics::flat_state(std::vector<double>& out) const {
  out.resize(static_cast<std::size_t>(flat_state_size()));
  double* write = out.data();
  *write++ = data_->time;
  const bool unchanged_since_step1 =
      static_cast<int>(qpos_after_step1_.size()) == model_->nq &&
      std::equal(qpos_after_step1_.begin(), qpos_after_step1_.end(), data_->qpos);
  write = unchanged_since_step1 ? std::copy(qpos_before_step1_.begin(), qpos_before_step1_.end(), write)
                                : std::copy(data_->qpos, data_->qpos + model_->nq, write);
  write = std::copy(data_->qvel, data_->qvel + model_->nv, write);
  write = std::copy(data_->act, data_->act + model_->na, write);
  std::copy(data_->qacc_warmstart, data_->qacc_warmstart + model_->nv, write);
}

void Physics::set_flat_state(const double* flat) {
  data_->time = *flat++;
  std::copy(flat, flat + model_->nq, data_->qpos);
  flat += model_->nq;
  std::copy(flat, flat + model_->nv, data_->qvel);
  flat += model_->nv;
  std::copy(flat, flat + model_->na, data_->act);
  flat += model_->na;
  std::copy(flat, flat + model_->nv, data_->qacc_warmstart);
  // Exactly what the previous step's closing mj_step1 computed, so that the next step() starts as
  // it did: mj_forward would also run the constraint solver, whose leftovers a later solve reuses.
  recompute_position_and_velocity();
}

int Physics::id(mjtObj type, const std::string& name) const {
  const int found = mj_name2id(model_, type, name.c_str());
  if (found < 0) {
    throw MujocoError("model has no " + std::string(mju_type2Str(type)) + " named '" + name + "'");
  }
  return found;
}

double& Physics::joint_qpos(const std::string& name) { return data_->qpos[model_->jnt_qposadr[joint_id(name)]]; }

double& Physics::joint_qvel(const std::string& name) { return data_->qvel[model_->jnt_dofadr[joint_id(name)]]; }

const double* Physics::sensor(const std::string& name) const {
  return data_->sensordata + model_->sensor_adr[sensor_id(name)];
}

}  // namespace skipframe
