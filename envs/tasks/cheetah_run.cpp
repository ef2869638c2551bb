// cheetah-run (dm_control suite/cheetah.py, run).
//
// A planar half-cheetah is rewarded linearly for forward speed, up to 1 at 10 m/s. Episodes start
// from random leg angles that are left to settle for 200 physics steps, so the body starts resting
// on the ground instead of dropping from its random pose.
#include <cmath>
#include <stdexcept>

#include "envs/task_registry.h"
#include "envs/tolerance.h"

namespace skipframe {
namespace {

constexpr double kRunSpeed = 10.0;  // m/s at and above which the reward is 1
constexpr int kSettleSteps = 200;   // physics steps with zero control before an episode starts

class CheetahRun : public Task {
 public:
  CheetahRun() {
    info_.name = "cheetah-run";
    info_.model_file = "cheetah.xml";
    info_.control_timestep = 0.0;  // cheetah.py gives none: one physics step (0.01 s) per control step
    info_.episode_steps = 1000;
    info_.default_action_repeat = 4;
    info_.camera = "side";
    info_.description = "run a planar half-cheetah forward as fast as possible, 1 at 10 m/s (6 actions)";
  }

  const TaskInfo& info() const override { return info_; }

  void initialize_episode(Physics& physics, RandomState& random) override {
    const mjModel* m = physics.model();
    mjData* d = physics.data();
    // cheetah.py indexes qpos by joint (assert nq == njnt): every joint here has one coordinate.
    if (m->nq != m->njnt) throw std::logic_error("cheetah-run: the model must have one qpos per joint");
    // numpy's vectorised uniform(lower, upper) over the limited joints draws them in joint order,
    // one random_sample each, exactly as these scalar draws do.
    for (int joint = 0; joint < m->njnt; ++joint) {
      if (!m->jnt_limited[joint]) continue;
      d->qpos[m->jnt_qposadr[joint]] = random.uniform(m->jnt_range[2 * joint], m->jnt_range[2 * joint + 1]);
    }
    // Settle with the zero control mj_resetData left in ctrl, stepped as dm_control's
    // physics.step(nstep=200) steps, then restart the clock as cheetah.py does.
    physics.step(kSettleSteps);
    d->time = 0.0;
  }

  void observation(const Physics& physics, std::vector<double>& out) const override {
    // position: qpos[1:] (all but the horizontal position, for translation invariance); velocity: qvel.
    const mjModel* m = physics.model();
    const mjData* d = physics.data();
    out.insert(out.end(), d->qpos + 1, d->qpos + m->nq);
    out.insert(out.end(), d->qvel, d->qvel + m->nv);
  }

  double reward(const Physics& physics) const override {
    const double speed = physics.sensor("torso_subtreelinvel")[0];
    return tolerance(speed, kRunSpeed, INFINITY, kRunSpeed, Sigmoid::Linear, 0.0);
  }

 private:
  TaskInfo info_;
};

}  // namespace

static const TaskRegistration registration{"cheetah-run", [] { return std::make_unique<CheetahRun>(); }, 10};

}  // namespace skipframe
