#include "monitor_vo/pose_refinement.h"

#include <cmath>

namespace monitor_vo {

std::string PoseRefinementOptions::Validate() const {
  return monitor_common::Check()
      .InRange("max_iterations", max_iterations, 1, 1000)
      .Positive("huber_px", huber_px)
      .NonNegative("min_update_norm", min_update_norm)
      .NonNegative("depth_noise_per_m", depth_noise_per_m)
      .error();
}

namespace {

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// Huber cost rho(r^2) and IRLS weight for a residual of norm e.
double HuberCost(double e, double k) { return e <= k ? 0.5 * e * e : k * (e - 0.5 * k); }
double HuberWeight(double e, double k) { return e <= k ? 1.0 : k / e; }

double TotalCost(const CameraOptions& camera, const Eigen::Isometry3d& T,
                 const std::vector<Eigen::Vector3d>& p_world,
                 const std::vector<Eigen::Vector2d>& uv, const std::vector<double>& depth_m,
                 double depth_noise, double k) {
  double cost = 0.0;
  if (depth_noise > 0) {
    for (size_t i = 0; i < depth_m.size(); ++i) {
      double r;
      if (DepthResidual(depth_noise, T, p_world[i], depth_m[i], &r, nullptr)) {
        cost += HuberCost(std::fabs(r), k);
      }
    }
  }
  for (size_t i = 0; i < p_world.size(); ++i) {
    const Eigen::Vector3d p = T * p_world[i];
    if (p.z() <= 1e-6) {
      cost += HuberCost(1e3, k);
      continue;
    }
    cost += HuberCost((camera.Project(p) - uv[i]).norm(), k);
  }
  return cost;
}

}  // namespace

Eigen::Isometry3d ExpSe3(const Eigen::Matrix<double, 6, 1>& delta) {
  const Eigen::Vector3d rho = delta.head<3>();
  const Eigen::Vector3d phi = delta.tail<3>();
  const double theta = phi.norm();
  Eigen::Matrix3d R, V;
  const Eigen::Matrix3d W = Skew(phi);
  if (theta < 1e-9) {
    R = Eigen::Matrix3d::Identity() + W;
    V = Eigen::Matrix3d::Identity() + 0.5 * W;
  } else {
    R = Eigen::AngleAxisd(theta, phi / theta).toRotationMatrix();
    const double t2 = theta * theta;
    V = Eigen::Matrix3d::Identity() + (1.0 - std::cos(theta)) / t2 * W +
        (theta - std::sin(theta)) / (t2 * theta) * W * W;
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = V * rho;
  return T;
}

bool DepthResidual(double depth_noise_per_m, const Eigen::Isometry3d& T_cam_world,
                   const Eigen::Vector3d& p_world, double depth_m, double* residual,
                   Eigen::Matrix<double, 1, 6>* jacobian) {
  if (depth_m <= 0 || depth_noise_per_m <= 0) return false;
  const Eigen::Vector3d p = T_cam_world * p_world;
  if (p.z() <= 1e-6) return false;
  const double scale = 1.0 / (depth_noise_per_m * depth_m * depth_m);
  *residual = (p.z() - depth_m) * scale;
  if (jacobian) *jacobian << 0, 0, scale, scale * p.y(), -scale * p.x(), 0;
  return true;
}

bool ReprojectionResidual(const CameraOptions& camera, const Eigen::Isometry3d& T_cam_world,
                          const Eigen::Vector3d& p_world, const Eigen::Vector2d& uv_observed,
                          Eigen::Vector2d* residual, Eigen::Matrix<double, 2, 6>* jacobian) {
  const Eigen::Vector3d p = T_cam_world * p_world;
  if (p.z() <= 1e-6) return false;
  const double iz = 1.0 / p.z();
  *residual = camera.Project(p) - uv_observed;
  if (jacobian) {
    Eigen::Matrix<double, 2, 3> d_proj;
    d_proj << camera.fx * iz, 0, -camera.fx * p.x() * iz * iz, 0, camera.fy * iz,
        -camera.fy * p.y() * iz * iz;
    Eigen::Matrix<double, 3, 6> d_point;
    d_point.leftCols<3>().setIdentity();
    d_point.rightCols<3>() = -Skew(p);
    *jacobian = d_proj * d_point;
  }
  return true;
}

RefinementResult RefinePose(const CameraOptions& camera, const PoseRefinementOptions& options,
                            const std::vector<Eigen::Vector3d>& p_world,
                            const std::vector<Eigen::Vector2d>& uv, const Eigen::Isometry3d& T_init,
                            const std::vector<double>& depth_m) {
  RefinementResult result;
  result.T_cam_world = T_init;
  const double k = options.huber_px;
  double cost = TotalCost(camera, T_init, p_world, uv, depth_m, options.depth_noise_per_m, k);
  result.initial_cost = cost;
  Eigen::Matrix<double, 6, 6> H;
  Eigen::Matrix<double, 6, 1> b;
  for (int it = 0; it < options.max_iterations; ++it) {
    H.setZero();
    b.setZero();
    for (size_t i = 0; i < p_world.size(); ++i) {
      Eigen::Vector2d r;
      Eigen::Matrix<double, 2, 6> J;
      if (!ReprojectionResidual(camera, result.T_cam_world, p_world[i], uv[i], &r, &J)) continue;
      const double w = HuberWeight(r.norm(), k);
      H.noalias() += w * J.transpose() * J;
      b.noalias() += w * J.transpose() * r;
    }
    for (size_t i = 0; i < depth_m.size(); ++i) {
      double r;
      Eigen::Matrix<double, 1, 6> J;
      if (!DepthResidual(options.depth_noise_per_m, result.T_cam_world, p_world[i], depth_m[i], &r,
                         &J)) {
        continue;
      }
      const double w = HuberWeight(std::fabs(r), k);
      H.noalias() += w * J.transpose() * J;
      b.noalias() += w * J.transpose() * r;
    }
    result.information = H;
    Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(H);
    if (ldlt.info() != Eigen::Success || ldlt.rcond() < 1e-12) break;
    Eigen::Matrix<double, 6, 1> delta = -ldlt.solve(b);
    ++result.iterations;
    bool improved = false;
    for (int halving = 0; halving < 4 && !improved; ++halving) {
      const Eigen::Isometry3d candidate = ExpSe3(delta) * result.T_cam_world;
      const double candidate_cost =
          TotalCost(camera, candidate, p_world, uv, depth_m, options.depth_noise_per_m, k);
      if (candidate_cost <= cost) {
        result.T_cam_world = candidate;
        cost = candidate_cost;
        improved = true;
      } else {
        delta *= 0.5;
      }
    }
    if (!improved || delta.norm() < options.min_update_norm) {
      result.converged = true;
      break;
    }
  }
  result.final_cost = cost;
  return result;
}

}  // namespace monitor_vo
