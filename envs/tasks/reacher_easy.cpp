// reacher-easy (dm_control suite/reacher.py, easy: target radius 0.05).
//
// A two-link planar arm must put its fingertip on a target placed at a random spot each episode.
// The reward is 1 while the fingertip touches the target, 0 otherwise (sparse).
#include <cmath>

#include "envs/randomizers.h"
#include "envs/task_registry.h"
#include "envs/tolerance.h"

namespace skipframe {
namespace {

constexpr double kBigTargetRadius = 0.05;  // reacher.py _BIG_TARGET (hard uses 0.015)

class ReacherEasy : public Task {
 public:
  ReacherEasy() {
    info_.name = "reacher-easy";
    info_.model_file = "reacher.xml";
    info_.control_timestep = 0.0;  // one physics step (0.02 s) per control step
    info_.episode_steps = 1000;
    info_.default_action_repeat = 4;
    info_.camera = "fixed";
    info_.description = "move a two-link planar arm's fingertip onto a random target (2 actions)";
  }

  const TaskInfo& info() const override { return info_; }

  void initialize_episode(Physics& physics, RandomState& random) override {
    // dm_control mutates the model here (target size and position); each DmcEnv owns its model,
    // so this cannot leak into another environment. Draw order: joints, angle, radius.
    mjModel* m = physics.model();
    const int target = physics.geom_id("target");
    m->geom_size[3 * target] = kBigTargetRadius;
    randomize_limited_and_rotational_joints(physics, random);
    const double angle = random.uniform(0.0, 2.0 * M_PI);
    const double radius = random.uniform(0.05, 0.20);
    m->geom_pos[3 * target + 0] = radius * std::sin(angle);
    m->geom_pos[3 * target + 1] = radius * std::cos(angle);
  }

  // The target's size and x-y position: a replay without them rewards and draws another target.
  void episode_model(const Physics& physics, std::vector<double>& out) const override {
    const mjModel* m = physics.model();
    const int target = physics.geom_id("target");
    out.insert(out.end(), {m->geom_size[3 * target], m->geom_pos[3 * target + 0], m->geom_pos[3 * target + 1]});
  }

  void set_episode_model(Physics& physics, const double* values) const override {
    mjModel* m = physics.model();
    const int target = physics.geom_id("target");
    m->geom_size[3 * target] = values[0];
    m->geom_pos[3 * target + 0] = values[1];
    m->geom_pos[3 * target + 1] = values[2];
  }

  // Contacts are off (reacher.xml): the target is seen and rewarded, never touched.
  bool episode_model_in_dynamics() const override { return false; }

  // to_target is the target's x-y less the finger's, and easy's target size never changes.
  bool episode_model_from_observation(const Physics& physics, const std::vector<double>& observation,
                                      std::vector<double>& out) const override {
    const int nq = physics.model()->nq;
    if (static_cast<int>(observation.size()) < nq + 2) return false;
    const double* finger = physics.data()->geom_xpos + 3 * physics.geom_id("finger");
    out.insert(out.end(), {kBigTargetRadius, observation[nq] + finger[0], observation[nq + 1] + finger[1]});
    return true;
  }

  void observation(const Physics& physics, std::vector<double>& out) const override {
    // position: qpos (shoulder, wrist); to_target: target - finger in x, y; velocity: qvel.
    const mjModel* m = physics.model();
    const mjData* d = physics.data();
    for (int i = 0; i < m->nq; ++i) out.push_back(d->qpos[i]);
    double to_target[2];
    finger_to_target(physics, to_target);
    out.push_back(to_target[0]);
    out.push_back(to_target[1]);
    for (int i = 0; i < m->nv; ++i) out.push_back(d->qvel[i]);
  }

  double reward(const Physics& physics) const override {
    // Touching: centre distance within the sum of the two radii (margin 0, an indicator).
    const mjModel* m = physics.model();
    const double radii = m->geom_size[3 * physics.geom_id("target")] + m->geom_size[3 * physics.geom_id("finger")];
    double to_target[2];
    finger_to_target(physics, to_target);
    // np.linalg.norm of a 2-vector: sqrt of the dot product.
    const double distance = std::sqrt(to_target[0] * to_target[0] + to_target[1] * to_target[1]);
    return tolerance(distance, 0.0, radii);
  }

 private:
  static void finger_to_target(const Physics& physics, double out[2]) {
    const mjData* d = physics.data();
    const int target = physics.geom_id("target");
    const int finger = physics.geom_id("finger");
    out[0] = d->geom_xpos[3 * target + 0] - d->geom_xpos[3 * finger + 0];
    out[1] = d->geom_xpos[3 * target + 1] - d->geom_xpos[3 * finger + 1];
  }

  TaskInfo info_;
};

}  // namespace

static const TaskRegistration registration{"reacher-easy", [] { return std::make_unique<ReacherEasy>(); }, 40};

}  // namespace skipframe
