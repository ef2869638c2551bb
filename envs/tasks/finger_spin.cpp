// finger-spin (dm_control suite/finger.py, spin).
//
// A planar two-link finger must flick a free-spinning body so that it keeps turning fast in the
// negative direction. The reward is 1 while the spinner turns at -15 rad/s or faster, 0 otherwise.
#include <cmath>
#include <stdexcept>

#include "envs/randomizers.h"
#include "envs/task_registry.h"

namespace skipframe {
namespace {

constexpr double kSpinVelocity = 15.0;    // finger.py _SPIN_VELOCITY, rad/s
constexpr double kSpinnerDamping = 0.03;  // set by Spin.initialize_episode (the XML says 0.5)
constexpr int kMaxResetAttempts = 1000;   // finger.py _set_random_joint_angles max_attempts

class FingerSpin : public Task {
 public:
  FingerSpin() {
    info_.name = "finger-spin";
    info_.model_file = "finger.xml";
    info_.control_timestep = 0.02;  // 2 physics steps of 0.01 s
    info_.episode_steps = 1000;
    info_.default_action_repeat = 2;
    info_.camera = "cam0";
    info_.description = "flick a free-spinning body with a two-link finger to keep it spinning (2 actions)";
  }

  const TaskInfo& info() const override { return info_; }

  void initialize_episode(Physics& physics, RandomState& random) override {
    // Model mutations first, as in Spin.initialize_episode. The target and tip sites only matter
    // to the turn tasks; an alpha of 0 takes them out of the pixels. site_rgba has 4 floats per
    // site (EnvPool's port uses a stride of 3 and leaves the tip visible).
    mjModel* m = physics.model();
    m->site_rgba[4 * physics.site_id("target") + 3] = 0.0f;
    m->site_rgba[4 * physics.site_id("tip") + 3] = 0.0f;
    m->dof_damping[m->jnt_dofadr[physics.joint_id("hinge")]] = kSpinnerDamping;

    // _set_random_joint_angles: redraw all joints until the finger starts clear of the spinner.
    for (int attempt = 0; attempt < kMaxResetAttempts; ++attempt) {
      randomize_limited_and_rotational_joints(physics, random);
      physics.forward_without_actuation();
      if (physics.data()->ncon == 0) return;
    }
    throw std::runtime_error("finger-spin: could not find a collision-free state after 1000 attempts");
  }

  // The spinner's damping (the model file's 0.5 until the first episode) and the sites' alphas: a
  // replay on an env that never began an episode would spin the body another way.
  void episode_model(const Physics& physics, std::vector<double>& out) const override {
    const mjModel* m = physics.model();
    out.insert(out.end(), {m->dof_damping[m->jnt_dofadr[physics.joint_id("hinge")]],
                           static_cast<double>(m->site_rgba[4 * physics.site_id("target") + 3]),
                           static_cast<double>(m->site_rgba[4 * physics.site_id("tip") + 3])});
  }

  void set_episode_model(Physics& physics, const double* values) const override {
    mjModel* m = physics.model();
    m->dof_damping[m->jnt_dofadr[physics.joint_id("hinge")]] = values[0];
    m->site_rgba[4 * physics.site_id("target") + 3] = static_cast<float>(values[1]);
    m->site_rgba[4 * physics.site_id("tip") + 3] = static_cast<float>(values[2]);
  }

  void observation(const Physics& physics, std::vector<double>& out) const override {
    // All from sensordata, as dm_control reads it.
    // position: proximal, distal joint angles, tip - spinner in x and z;
    // velocity: proximal, distal, hinge; touch: log1p of the two touch sensors.
    const double* tip = physics.sensor("tip");
    const double* spinner = physics.sensor("spinner");
    out.push_back(*physics.sensor("proximal"));
    out.push_back(*physics.sensor("distal"));
    out.push_back(tip[0] - spinner[0]);
    out.push_back(tip[2] - spinner[2]);
    out.push_back(*physics.sensor("proximal_velocity"));
    out.push_back(*physics.sensor("distal_velocity"));
    out.push_back(*physics.sensor("hinge_velocity"));
    out.push_back(std::log1p(*physics.sensor("touchtop")));
    out.push_back(std::log1p(*physics.sensor("touchbottom")));
  }

  double reward(const Physics& physics) const override {
    return *physics.sensor("hinge_velocity") <= -kSpinVelocity ? 1.0 : 0.0;
  }

 private:
  TaskInfo info_;
};

}  // namespace

static const TaskRegistration registration{"finger-spin", [] { return std::make_unique<FingerSpin>(); }, 70};

}  // namespace skipframe
