// Nonlinear refinement of a camera pose from 3D-2D correspondences: Gauss-Newton on the
// reprojection error, plus, where the current frame measured the feature's depth, the depth error
// scaled to pixel-equivalent units (divided by sigma_z = depth_noise_per_m * z^2, 1 sigma = 1 px),
// each with a Huber loss (iteratively reweighted); left-multiplicative SE(3) update
// T_cam_world <- exp(delta) * T_cam_world, delta = (rho, phi) (translation, rotation) [m, rad].
// The depth term separates sideways translation from rotation, which reprojection alone confuses
// when the scene's depth range is small.
#ifndef MONITOR_VO_POSE_REFINEMENT_H_
#define MONITOR_VO_POSE_REFINEMENT_H_

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "monitor_vo/camera.h"

namespace monitor_vo {

struct PoseRefinementOptions {
  int max_iterations = 10;           // Gauss-Newton iterations, >= 1
  double huber_px = 1.5;             // Huber threshold on the reprojection error [px], > 0
  double min_update_norm = 1e-7;     // stop when |delta| falls below this [m or rad], >= 0
  double depth_noise_per_m = 0.003;  // depth sigma = this * z^2 [1/m]; 0 disables the depth term

  template <class V>
  void Visit(V& v) {
    v("max_iterations", max_iterations);
    v("huber_px", huber_px);
    v("min_update_norm", min_update_norm);
    v("depth_noise_per_m", depth_noise_per_m);
  }
  std::string Validate() const;
};

// Reprojection residual u_predicted - u_observed of p_world under T_cam_world and its Jacobian
// with respect to the left perturbation delta (2x6, columns rho then phi). False when the point is
// behind the camera (z <= 1e-6), then residual and jacobian are untouched.
bool ReprojectionResidual(const CameraOptions& camera, const Eigen::Isometry3d& T_cam_world,
                          const Eigen::Vector3d& p_world, const Eigen::Vector2d& uv_observed,
                          Eigen::Vector2d* residual, Eigen::Matrix<double, 2, 6>* jacobian);

// Depth residual ((T p_world).z - depth_m) / (depth_noise_per_m * depth_m^2) and its 1x6
// Jacobian; false when the point is behind the camera or depth_m <= 0.
bool DepthResidual(double depth_noise_per_m, const Eigen::Isometry3d& T_cam_world,
                   const Eigen::Vector3d& p_world, double depth_m, double* residual,
                   Eigen::Matrix<double, 1, 6>* jacobian);

// exp map of se(3) (rho, phi) to an isometry.
Eigen::Isometry3d ExpSe3(const Eigen::Matrix<double, 6, 1>& delta);

struct RefinementResult {
  Eigen::Isometry3d T_cam_world = Eigen::Isometry3d::Identity();
  int iterations = 0;
  double initial_cost = 0.0;  // robust cost at the start
  double final_cost = 0.0;    // robust cost at the end
  bool converged = false;
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();  // J^T W J
};

// Refines T_cam_world over the correspondences (same size vectors; depth_m empty or of the same
// size, entries <= 0 = no depth). Keeps the initial pose when the system is singular. Never
// increases the robust cost (a step that would is halved, then dropped).
RefinementResult RefinePose(const CameraOptions& camera, const PoseRefinementOptions& options,
                            const std::vector<Eigen::Vector3d>& p_world,
                            const std::vector<Eigen::Vector2d>& uv, const Eigen::Isometry3d& T_init,
                            const std::vector<double>& depth_m = {});

}  // namespace monitor_vo

#endif  // MONITOR_VO_POSE_REFINEMENT_H_
