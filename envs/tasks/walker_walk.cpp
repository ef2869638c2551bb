// walker-walk (dm_control suite/walker.py, walk: move_speed 1).
//
// A planar biped is rewarded for keeping its torso high and upright while moving forward:
// reward = stand * (5 * move + 1) / 6, stand = (3 * standing + upright) / 4, with standing a
// Gaussian tolerance of torso height (1 from 1.2 m), upright (1 + torso zz) / 2, and move linear in
// the centre-of-mass speed, 1 at 1 m/s. Episodes start from a random pitch and random joint angles.
#include <cmath>

#include "envs/randomizers.h"
#include "envs/task_registry.h"
#include "envs/tolerance.h"

namespace skipframe {
namespace {

constexpr double kStandHeight = 1.2;  // torso height (m) from which standing is 1
constexpr double kWalkSpeed = 1.0;    // m/s at and above which move is 1

class WalkerWalk : public Task {
 public:
  WalkerWalk() {
    info_.name = "walker-walk";
    info_.model_file = "walker.xml";
    info_.control_timestep = 0.025;  // 10 physics steps of 0.0025 s
    info_.episode_steps = 1000;      // 25 s
    info_.default_action_repeat = 2;
    info_.camera = "side";
    info_.description = "walk a planar biped forward upright, 1 at 1 m/s with the torso above 1.2 m (6 actions)";
  }

  const TaskInfo& info() const override { return info_; }

  void initialize_episode(Physics& physics, RandomState& random) override {
    // rootz and rootx are unlimited slides and stay at 0; rooty, then the six leg hinges, are drawn.
    randomize_limited_and_rotational_joints(physics, random);
  }

  void observation(const Physics& physics, std::vector<double>& out) const override {
    // orientations: xx and xz of every body's rotation but the world's (xmat[1:]), body by body;
    // height: torso z; velocity: qvel.
    const mjModel* m = physics.model();
    const mjData* d = physics.data();
    for (int body = 1; body < m->nbody; ++body) {
      out.push_back(d->xmat[9 * body + 0]);  // xx
      out.push_back(d->xmat[9 * body + 2]);  // xz
    }
    out.push_back(torso_height(physics));
    out.insert(out.end(), d->qvel, d->qvel + m->nv);
  }

  double reward(const Physics& physics) const override {
    const double standing = tolerance(torso_height(physics), kStandHeight, INFINITY, kStandHeight / 2.0);
    const double upright = (1.0 + physics.data()->xmat[9 * physics.body_id("torso") + 8]) / 2.0;  // zz
    const double stand = (3.0 * standing + upright) / 4.0;
    const double speed = physics.sensor("torso_subtreelinvel")[0];
    const double move = tolerance(speed, kWalkSpeed, INFINITY, kWalkSpeed / 2.0, Sigmoid::Linear, 0.5);
    return stand * (5.0 * move + 1.0) / 6.0;
  }

 private:
  static double torso_height(const Physics& physics) {
    return physics.data()->xpos[3 * physics.body_id("torso") + 2];
  }

  TaskInfo info_;
};

}  // namespace

static const TaskRegistration registration{"walker-walk", [] { return std::make_unique<WalkerWalk>(); }, 60};

}  // namespace skipframe
