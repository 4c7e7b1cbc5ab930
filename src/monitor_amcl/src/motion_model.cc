#include "monitor_amcl/motion_model.h"

#include <algorithm>
#include <cmath>

#include "monitor_common/robot_geometry.h"

namespace monitor_amcl {

using monitor_common::WrapAngle;

OdometryStep DecomposeOdometry(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  OdometryStep s;
  const double dx = b.x() - a.x(), dy = b.y() - a.y();
  s.trans = std::hypot(dx, dy);
  s.rot1 = s.trans < 0.01 ? 0.0 : WrapAngle(std::atan2(dy, dx) - a.z());
  s.rot2 = WrapAngle(b.z() - a.z() - s.rot1);
  // Driving backwards is a small rotation plus a negative translation, not a half-turn.
  s.rot1_noise = std::min(std::abs(s.rot1), std::abs(WrapAngle(s.rot1 - M_PI)));
  s.rot2_noise = std::min(std::abs(s.rot2), std::abs(WrapAngle(s.rot2 - M_PI)));
  return s;
}

Eigen::Vector3d MotionStd(const OdometryStep& s, const MotionNoise& n) {
  const double r1 = s.rot1_noise, r2 = s.rot2_noise, t = s.trans;
  if (n.corrected) {
    return {std::sqrt(n.alpha1 * r1 * r1 + n.alpha2 * t * t),
            std::sqrt(n.alpha3 * t * t + n.alpha4 * (r1 * r1 + r2 * r2)),
            std::sqrt(n.alpha1 * r2 * r2 + n.alpha2 * t * t)};
  }
  return {n.alpha1 * r1 + n.alpha2 * t, n.alpha3 * t + n.alpha4 * (r1 + r2),
          n.alpha1 * r2 + n.alpha2 * t};
}

Eigen::Vector3d SampleMotion(const Eigen::Vector3d& pose, const OdometryStep& s,
                             const Eigen::Vector3d& std, std::mt19937_64* rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  const double rot1 = s.rot1 - std.x() * n01(*rng);
  const double trans = s.trans - std.y() * n01(*rng);
  const double rot2 = s.rot2 - std.z() * n01(*rng);
  const double heading = pose.z() + rot1;
  return {pose.x() + trans * std::cos(heading), pose.y() + trans * std::sin(heading),
          WrapAngle(heading + rot2)};
}

}  // namespace monitor_amcl
