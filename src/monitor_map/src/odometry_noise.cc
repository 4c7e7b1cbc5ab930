#include "monitor_map/odometry_noise.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include "monitor_common/robot_geometry.h"

namespace monitor_map {

std::string OdometryNoiseOptions::Validate() const {
  return monitor_common::Check()
      .NonNegative("k_trans_per_m", k_trans_per_m)
      .NonNegative("k_trans_per_rad", k_trans_per_rad)
      .NonNegative("k_rot_per_rad", k_rot_per_rad)
      .NonNegative("k_rot_per_m", k_rot_per_m)
      .NonNegative("drift_rate_std", drift_rate_std)
      .NonNegative("drift_walk_std", drift_walk_std)
      .error();
}

OdometryNoiseOptions OdometryNoiseOptions::Level(const std::string& level) {
  OdometryNoiseOptions o;
  if (level == "default") return o;
  if (level == "harsh") {
    o.k_trans_per_m = 0.15;
    o.k_trans_per_rad = 0.03;
    o.k_rot_per_rad = 0.15;
    o.k_rot_per_m = 0.03;
    o.drift_rate_std = 0.03;
    o.drift_walk_std = 0.005;
    return o;
  }
  throw std::invalid_argument("unknown noise level '" + level + "' (default, harsh)");
}

std::vector<Eigen::Vector3d> CorruptOdometry(const std::vector<Eigen::Vector3d>& truth,
                                             const OdometryNoiseOptions& o, uint64_t seed) {
  using monitor_common::WrapAngle;
  std::vector<Eigen::Vector3d> out;
  if (truth.empty()) return out;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  double drift = o.drift_rate_std * n01(rng);
  out.push_back(truth[0]);
  Eigen::Vector3d current = truth[0];
  for (size_t k = 1; k < truth.size(); ++k) {
    const Eigen::Vector3d& a = truth[k - 1];
    const Eigen::Vector3d& b = truth[k];
    const double ca = std::cos(a.z()), sa = std::sin(a.z());
    const double wx = b.x() - a.x(), wy = b.y() - a.y();
    const double dx = ca * wx + sa * wy, dy = -sa * wx + ca * wy;  // step in the frame of a
    const double dtheta = WrapAngle(b.z() - a.z());
    const double trans = std::hypot(dx, dy), rot = std::abs(dtheta);
    const double sigma_t = o.k_trans_per_m * trans + o.k_trans_per_rad * rot;
    const double sigma_r = o.k_rot_per_rad * rot + o.k_rot_per_m * trans;
    const double e_t = sigma_t * n01(rng), e_r = sigma_r * n01(rng);
    drift += o.drift_walk_std * std::sqrt(trans) * n01(rng);
    const double scale = trans > 1e-9 ? 1.0 + e_t / trans : 1.0;
    const double ce = std::cos(0.5 * e_r), se = std::sin(0.5 * e_r);
    const double ndx = scale * (ce * dx - se * dy), ndy = scale * (se * dx + ce * dy);
    const double ndtheta = dtheta + e_r + drift * trans;
    const double cc = std::cos(current.z()), sc = std::sin(current.z());
    current = Eigen::Vector3d(current.x() + cc * ndx - sc * ndy, current.y() + sc * ndx + cc * ndy,
                              WrapAngle(current.z() + ndtheta));
    out.push_back(current);
  }
  return out;
}

}  // namespace monitor_map
