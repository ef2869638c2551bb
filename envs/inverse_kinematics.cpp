#include "envs/inverse_kinematics.h"

#include <Eigen/Dense>
#include <stdexcept>

namespace skipframe {
namespace {

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

// The 6-d pose error: target minus current position, and the rotation taking the current
// orientation to the target one as an angular velocity over unit time (world frame).
double pose_error(const mjData* d, int site_id, const double target_pos[3], const double target_quat[4],
                  double rotation_weight, Vector6& error) {
  const double* site_pos = d->site_xpos + 3 * site_id;
  for (int i = 0; i < 3; ++i) error[i] = target_pos[i] - site_pos[i];
  double site_quat[4], inverse_site_quat[4], error_quat[4], rotation_error[3];
  mju_mat2Quat(site_quat, d->site_xmat + 9 * site_id);
  mju_negQuat(inverse_site_quat, site_quat);
  mju_mulQuat(error_quat, target_quat, inverse_site_quat);
  mju_quat2Vel(rotation_error, error_quat, 1.0);
  for (int i = 0; i < 3; ++i) error[3 + i] = rotation_error[i];
  return error.head<3>().norm() + rotation_weight * error.tail<3>().norm();
}

// dm_control's nullspace_method: the damped normal equations while damping is on, otherwise the
// minimum-norm least-squares step (numpy's lstsq).
Eigen::VectorXd joint_step(const Eigen::MatrixXd& jacobian, const Vector6& error, double damping) {
  if (damping > 0.0) {
    Eigen::MatrixXd hessian = jacobian.transpose() * jacobian;
    hessian.diagonal().array() += damping;
    return hessian.ldlt().solve(jacobian.transpose() * error);
  }
  return jacobian.completeOrthogonalDecomposition().solve(error);
}

}  // namespace

InverseKinematicsResult solve_site_pose(const mjModel* m, mjData* d, int site_id, const double target_pos[3],
                                        const double target_quat[4], const std::vector<int>& dofs,
                                        const InverseKinematicsOptions& options) {
  if (site_id < 0 || site_id >= m->nsite) throw std::invalid_argument("solve_site_pose: no such site");
  for (int dof : dofs) {
    if (dof < 0 || dof >= m->nv) throw std::invalid_argument("solve_site_pose: dof index out of range");
  }
  const int k = static_cast<int>(dofs.size());
  RowMajorMatrix full_jacobian(6, m->nv);
  Eigen::MatrixXd jacobian(6, k);
  std::vector<double> update(m->nv, 0.0);
  Vector6 error;
  InverseKinematicsResult result;

  mj_fwdPosition(m, d);  // the site pose must describe the starting qpos
  for (int step = 0; step < options.max_steps; ++step) {
    result.steps = step;
    result.error_norm = pose_error(d, site_id, target_pos, target_quat, options.rotation_weight, error);
    if (result.error_norm < options.tolerance) {
      result.success = true;
      break;
    }
    // Rows 0-2: translational Jacobian; rows 3-5: rotational.
    mj_jacSite(m, d, full_jacobian.data(), full_jacobian.data() + 3 * m->nv, site_id);
    for (int j = 0; j < k; ++j) jacobian.col(j) = full_jacobian.col(dofs[j]);
    const double damping =
        result.error_norm > options.regularization_threshold ? options.regularization_strength : 0.0;
    Eigen::VectorXd dq = joint_step(jacobian, error, damping);
    const double update_norm = dq.norm();
    // A step that is large for the error it removes means a local minimum: stop trying.
    if (result.error_norm / update_norm > options.progress_threshold) break;
    if (update_norm > options.max_update_norm) dq *= options.max_update_norm / update_norm;
    for (int j = 0; j < k; ++j) update[dofs[j]] = dq[j];
    mj_integratePos(m, d->qpos, update.data(), 1.0);
    mj_fwdPosition(m, d);
  }
  return result;
}

}  // namespace skipframe
