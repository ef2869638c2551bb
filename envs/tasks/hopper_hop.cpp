// hopper-hop (dm_control suite/hopper.py, hop).
//
// A planar one-legged hopper is rewarded for hopping forward while its torso stays well above its
// foot: reward = standing * hopping, with standing an indicator of torso-over-foot height in
// [0.6, 2] m and hopping linear in forward speed, 1 at 2 m/s. Episodes start from a random pitch
// and random joint angles, so the hopper usually falls first and has to get up.
#include <cmath>

#include "envs/randomizers.h"
#include "envs/task_registry.h"
#include "envs/tolerance.h"

namespace skipframe {
namespace {

constexpr double kStandHeight = 0.6;  // torso over foot (m) from which standing counts
constexpr double kMaxHeight = 2.0;    // ... up to which it counts
constexpr double kHopSpeed = 2.0;     // m/s at and above which hopping is 1

class HopperHop : public Task {
 public:
  HopperHop() {
    info_.name = "hopper-hop";
    info_.model_file = "hopper.xml";
    info_.control_timestep = 0.02;  // 4 physics steps of 0.005 s
    info_.episode_steps = 1000;     // 20 s
    info_.default_action_repeat = 4;
    info_.camera = "cam0";
    info_.description = "hop a planar one-legged hopper forward, 1 at 2 m/s while upright (4 actions)";
  }

  const TaskInfo& info() const override { return info_; }

  void initialize_episode(Physics& physics, RandomState& random) override {
    // rootx and rootz are unlimited slides and stay at 0; rooty, then the four leg hinges, are drawn.
    randomize_limited_and_rotational_joints(physics, random);
  }

  void observation(const Physics& physics, std::vector<double>& out) const override {
    // position: qpos[1:] (all but the horizontal position); velocity: qvel; touch: log1p of the
    // toe and heel contact forces.
    const mjModel* m = physics.model();
    const mjData* d = physics.data();
    out.insert(out.end(), d->qpos + 1, d->qpos + m->nq);
    out.insert(out.end(), d->qvel, d->qvel + m->nv);
    out.push_back(std::log1p(physics.sensor("touch_toe")[0]));
    out.push_back(std::log1p(physics.sensor("touch_heel")[0]));
  }

  double reward(const Physics& physics) const override {
    const mjData* d = physics.data();
    // Heights of the bodies' centres of mass (xipos), not of their frames.
    const double height = d->xipos[3 * physics.body_id("torso") + 2] - d->xipos[3 * physics.body_id("foot") + 2];
    const double standing = tolerance(height, kStandHeight, kMaxHeight);
    const double speed = physics.sensor("torso_subtreelinvel")[0];
    const double hopping = tolerance(speed, kHopSpeed, INFINITY, kHopSpeed / 2.0, Sigmoid::Linear, 0.5);
    return standing * hopping;
  }

 private:
  TaskInfo info_;
};

}  // namespace

static const TaskRegistration registration{"hopper-hop", [] { return std::make_unique<HopperHop>(); }, 50};

}  // namespace skipframe
