// ball_in_cup-catch (dm_control suite/ball_in_cup.py, catch).
//
// The agent moves a cup in the x-z plane; a ball hangs from the cup on a string. The reward is 1
// while the ball is inside the cup, 0 otherwise (sparse).
#include <cmath>

#include "envs/task_registry.h"

namespace skipframe {
namespace {

class BallInCupCatch : public Task {
 public:
  BallInCupCatch() {
    info_.name = "ball_in_cup-catch";
    info_.model_file = "ball_in_cup.xml";
    info_.control_timestep = 0.02;  // 10 physics steps of MuJoCo's default 0.002 s
    info_.episode_steps = 1000;
    info_.default_action_repeat = 4;  // PlaNet's final code, CURL, RAD (Kaixhin's PlaNet uses 6)
    info_.camera = "cam0";
    info_.description = "swing a ball on a string into a cup moved in the x-z plane (2 actions)";
  }

  const TaskInfo& info() const override { return info_; }

  void initialize_episode(Physics& physics, RandomState& random) override {
    // Rejection sampling, as dm_control does: redraw the ball until it starts clear of the cup
    // (and of the floor). The cup stays at its rest position; velocities stay 0.
    do {
      physics.joint_qpos("ball_x") = random.uniform(-0.2, 0.2);
      physics.joint_qpos("ball_z") = random.uniform(0.2, 0.5);
      physics.forward_without_actuation();
    } while (physics.data()->ncon > 0);
  }

  void observation(const Physics& physics, std::vector<double>& out) const override {
    // position: qpos (cup_x, cup_z, ball_x, ball_z); velocity: qvel.
    const mjModel* m = physics.model();
    const mjData* d = physics.data();
    for (int i = 0; i < m->nq; ++i) out.push_back(d->qpos[i]);
    for (int i = 0; i < m->nv; ++i) out.push_back(d->qvel[i]);
  }

  double reward(const Physics& physics) const override {
    // Physics.in_target: the ball's centre lies strictly inside the target box shrunk by the ball
    // radius, in x and in z (y is not a degree of freedom). Sizes are read from the model, as
    // dm_control reads them.
    const mjModel* m = physics.model();
    const mjData* d = physics.data();
    const int target = physics.site_id("target");
    const int ball_body = physics.body_id("ball");
    const double ball_radius = m->geom_size[3 * physics.geom_id("ball")];
    const double dx = std::abs(d->site_xpos[3 * target + 0] - d->xpos[3 * ball_body + 0]);
    const double dz = std::abs(d->site_xpos[3 * target + 2] - d->xpos[3 * ball_body + 2]);
    const bool inside = dx < m->site_size[3 * target + 0] - ball_radius &&
                        dz < m->site_size[3 * target + 2] - ball_radius;
    return inside ? 1.0 : 0.0;
  }

 private:
  TaskInfo info_;
};

}  // namespace

static const TaskRegistration registration{"ball_in_cup-catch", [] { return std::make_unique<BallInCupCatch>(); }, 30};

}  // namespace skipframe
