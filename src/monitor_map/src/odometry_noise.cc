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
    const double dx = b.x() - a.x(), dy = b.y() - a.y();
    const double trans = std::hypot(dx, dy);
    const double rot1 = trans < 1e-3 ? 0.0 : WrapAngle(std::atan2(dy, dx) - a.z());
    const double rot2 = WrapAngle(b.z() - a.z() - rot1);
    const double trans_n =
        trans + (o.k_trans_per_m * trans + o.k_trans_per_rad * (std::abs(rot1) + std::abs(rot2))) *
                    n01(rng);
    const double rot1_n =
        rot1 + (o.k_rot_per_rad * std::abs(rot1) + o.k_rot_per_m * trans) * n01(rng);
    drift += o.drift_walk_std * std::sqrt(trans) * n01(rng);
    const double rot2_n = rot2 +
                          (o.k_rot_per_rad * std::abs(rot2) + o.k_rot_per_m * trans) * n01(rng) +
                          drift * trans;
    const double heading = current.z() + rot1_n;
    current =
        Eigen::Vector3d(current.x() + trans_n * std::cos(heading),
                        current.y() + trans_n * std::sin(heading), WrapAngle(heading + rot2_n));
    out.push_back(current);
  }
  return out;
}

}  // namespace monitor_map
