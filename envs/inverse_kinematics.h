#pragma once
// Inverse kinematics for a site: joint positions that put the site at a target position and
// orientation, by damped least squares on MuJoCo's site Jacobian (mj_jacSite).
//
// A port of dm_control's utils/inverse_kinematics.qpos_from_site_pose, with its defaults: Newton
// steps on the 6-d pose error (position, and rotation as an angular velocity), damped while the
// error is large, capped in size, stopped when a step buys too little progress.
#include <mujoco/mujoco.h>

#include <vector>

namespace skipframe {

struct InverseKinematicsOptions {
  double tolerance = 1e-14;               // success when the weighted error norm is below this
  double rotation_weight = 1.0;           // weight of the rotation error in the error norm
  double regularization_threshold = 0.1;  // damp (regularize) while the error norm exceeds this
  double regularization_strength = 3e-2;  // the damping: lambda in (J'J + lambda I) dq = J'e
  double max_update_norm = 2.0;           // joint steps are scaled down to at most this norm
  double progress_threshold = 20.0;       // give up when error / step norm exceeds this
  int max_steps = 100;
};

struct InverseKinematicsResult {
  bool success = false;
  double error_norm = 0.0;  // |position error| + rotation_weight * |rotation error| at the end
  int steps = 0;
};

// Moves the degrees of freedom `dofs` (indices into qvel; other joints stay put) from the current
// d->qpos so that site `site_id` reaches `target_pos` (world frame, 3 values) with orientation
// `target_quat` (w, x, y, z). Works in place: d->qpos holds the result and d holds its
// mj_fwdPosition quantities. Joint limits are not enforced, as in dm_control.
InverseKinematicsResult solve_site_pose(const mjModel* m, mjData* d, int site_id, const double target_pos[3],
                                        const double target_quat[4], const std::vector<int>& dofs,
                                        const InverseKinematicsOptions& options = {});

}  // namespace skipframe
