// cartpole-swingup (dm_control suite/cartpole.py, swing_up, one pole, smooth reward).
//
// The pole starts hanging down; the reward is high only when it is upright, the cart is centred,
// the pole turns slowly and little force is used.
#include <cmath>

#include "envs/task_registry.h"
#include "envs/tolerance.h"

namespace skipframe {
namespace {

class CartpoleSwingup : public Task {
 public:
  CartpoleSwingup() {
    info_.name = "cartpole-swingup";
    info_.model_file = "cartpole.xml";
    info_.control_timestep = 0.0;  // one physics step (0.01 s) per control step
    info_.episode_steps = 1000;
    info_.default_action_repeat = 8;
    info_.camera = "fixed";
    info_.description = "swing a pole up from hanging and balance it on a moving cart (1 action)";
  }

  const TaskInfo& info() const override { return info_; }

  void initialize_episode(Physics& physics, RandomState& random) override {
    // Draw order matters: numpy pairs Gaussians, so the hinge draw uses the slider draw's twin.
    physics.joint_qpos("slider") = 0.01 * random.randn();
    physics.joint_qpos("hinge_1") = M_PI + 0.01 * random.randn();
    mjData* d = physics.data();
    const int nv = physics.model()->nv;
    for (int i = 2; i < nv; ++i) d->qpos[i] = 0.1 * random.randn();  // no extra poles: no draws
    for (int i = 0; i < nv; ++i) d->qvel[i] = 0.01 * random.randn();
  }

  void observation(const Physics& physics, std::vector<double>& out) const override {
    // position: cart x, pole cos, pole sin; velocity: qvel.
    const mjData* d = physics.data();
    const int pole = physics.body_id("pole_1");
    out.push_back(d->qpos[0]);
    out.push_back(pole_cosine(physics));
    out.push_back(d->xmat[9 * pole + 2]);  // xmat xz
    for (int i = 0; i < physics.model()->nv; ++i) out.push_back(d->qvel[i]);
  }

  double reward(const Physics& physics) const override {
    const mjData* d = physics.data();
    const double upright = (pole_cosine(physics) + 1.0) / 2.0;
    const double centered = (1.0 + tolerance(d->qpos[0], 0.0, 0.0, 2.0)) / 2.0;
    const double control = tolerance(d->ctrl[0], 0.0, 0.0, 1.0, Sigmoid::Quadratic, 0.0);
    const double small_control = (4.0 + control) / 5.0;
    double smallest = 1.0;
    for (int i = 1; i < physics.model()->nv; ++i) smallest = std::min(smallest, tolerance(d->qvel[i], 0.0, 0.0, 5.0));
    const double small_velocity = (1.0 + smallest) / 2.0;
    return upright * small_control * small_velocity * centered;
  }

 private:
  double pole_cosine(const Physics& physics) const {
    return physics.data()->xmat[9 * physics.body_id("pole_1") + 8];  // xmat zz
  }

  TaskInfo info_;
};

}  // namespace

static const TaskRegistration registration{"cartpole-swingup", [] { return std::make_unique<CartpoleSwingup>(); }, 20};

}  // namespace skipframe
