#include "monitor_amcl/motion_model.h"

#include <algorithm>
#include <cmath>
#include <vector>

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

namespace {

// Inverse of the standard normal CDF (Acklam's rational approximation, |error| < 1.2e-9).
double InverseNormalCdf(double p) {
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  if (p < 0.02425) {
    const double q = std::sqrt(-2 * std::log(p));
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  if (p > 1 - 0.02425) return -InverseNormalCdf(1 - p);
  const double q = p - 0.5, r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
}

constexpr int kTableBits = 12;
constexpr int kTableSize = 1 << kTableBits;

const float* NormalTable() {
  static const std::vector<float> table = [] {
    std::vector<float> t(kTableSize + 1);
    for (int i = 0; i <= kTableSize; ++i) {
      t[i] = static_cast<float>(InverseNormalCdf((std::min(i, kTableSize - 1) + 0.5) / kTableSize));
    }
    return t;
  }();
  return table.data();
}

}  // namespace

double NormalSampler::operator()() {
  if (!have_half_) bits_ = rng_();
  const uint32_t u = have_half_ ? static_cast<uint32_t>(bits_ >> 32) : static_cast<uint32_t>(bits_);
  have_half_ = !have_half_;
  const float* t = NormalTable();
  const uint32_t i = u >> (32 - kTableBits);
  const float f =
      static_cast<float>(u & ((1u << (32 - kTableBits)) - 1)) * (1.0f / (1u << (32 - kTableBits)));
  return t[i] + f * (t[i + 1] - t[i]);
}

Eigen::Vector3d SampleMotion(const Eigen::Vector3d& pose, const OdometryStep& s,
                             const Eigen::Vector3d& std, NormalSampler* normal) {
  const double rot1 = s.rot1 - std.x() * (*normal)();
  const double trans = s.trans - std.y() * (*normal)();
  const double rot2 = s.rot2 - std.z() * (*normal)();
  const double heading = pose.z() + rot1;
  return {pose.x() + trans * std::cos(heading), pose.y() + trans * std::sin(heading),
          WrapAngle(heading + rot2)};
}

}  // namespace monitor_amcl
