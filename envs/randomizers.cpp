#include "envs/randomizers.h"

#include <cmath>

namespace skipframe {
namespace {

// Divides by the Euclidean norm, as numpy's `v /= np.linalg.norm(v)` does.
void normalize(double* values, int count) {
  double squares = 0.0;
  for (int i = 0; i < count; ++i) squares += values[i] * values[i];
  const double norm = std::sqrt(squares);
  for (int i = 0; i < count; ++i) values[i] /= norm;
}

}  // namespace

void random_limited_quaternion(RandomState& random, double limit, double quaternion[4]) {
  double axis[3];
  for (double& component : axis) component = random.randn();
  normalize(axis, 3);
  const double angle = random.random_sample() * limit;
  mju_axisAngle2Quat(quaternion, axis, angle);
}

void randomize_limited_and_rotational_joints(Physics& physics, RandomState& random) {
  const mjModel* m = physics.model();
  double* qpos = physics.data()->qpos;
  for (int joint = 0; joint < m->njnt; ++joint) {
    double* joint_qpos = qpos + m->jnt_qposadr[joint];
    const double range_min = m->jnt_range[2 * joint];
    const double range_max = m->jnt_range[2 * joint + 1];
    const int type = m->jnt_type[joint];
    if (m->jnt_limited[joint]) {
      if (type == mjJNT_HINGE || type == mjJNT_SLIDE) {
        joint_qpos[0] = random.uniform(range_min, range_max);
      } else if (type == mjJNT_BALL) {
        random_limited_quaternion(random, range_max, joint_qpos);
      }
    } else {
      if (type == mjJNT_HINGE) {
        joint_qpos[0] = random.uniform(-M_PI, M_PI);
      } else if (type == mjJNT_BALL) {
        for (int i = 0; i < 4; ++i) joint_qpos[i] = random.randn();
        normalize(joint_qpos, 4);
      } else if (type == mjJNT_FREE) {
        // qpos of a free joint is position (3) then quaternion (4); only the rotation is drawn.
        for (int i = 0; i < 4; ++i) joint_qpos[3 + i] = random.random_sample();
        normalize(joint_qpos + 3, 4);
      }
    }
  }
}

}  // namespace skipframe
