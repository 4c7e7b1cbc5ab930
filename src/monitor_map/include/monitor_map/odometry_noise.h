// Odometry corruption for evaluating localization on logs whose odometry is already corrected.
//
// Noise model, per step k between consecutive laser messages, on the true relative motion
// (dx, dy, dtheta) in the frame of the previous pose, trans = |(dx, dy)|, rot = |dtheta|:
//   sigma_t = k_trans_per_m * trans + k_trans_per_rad * rot      (translation length)
//   sigma_r = k_rot_per_rad * rot + k_rot_per_m * trans          (heading change)
//   e_t ~ N(0, sigma_t^2), e_r ~ N(0, sigma_r^2)
//   (dx', dy') = (1 + e_t / trans) * Rot(e_r / 2) * (dx, dy)    (the heading error builds up
//                                                                 during the step: half of it
//                                                                 turns the translation)
//   dtheta'    = dtheta + e_r + b_k * trans
// with a slow heading drift b_k [rad/m]: b_0 ~ N(0, drift_rate_std^2), then a random walk
// b_k = b_(k-1) + N(0, drift_walk_std^2 * trans). A robot at rest gets no noise. The corrupted
// odometry starts at the first true pose and integrates the corrupted steps. Deterministic for a
// given seed.
//
// Levels: "default" (5 % translation, 5 % rotation, 0.01 rad/m cross terms, drift 0.01 rad/m) and
// "harsh" (15 %, 15 %, 0.03, drift 0.03 rad/m).
#ifndef MONITOR_MAP_ODOMETRY_NOISE_H_
#define MONITOR_MAP_ODOMETRY_NOISE_H_

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "monitor_common/options.h"

namespace monitor_map {

struct OdometryNoiseOptions {
  double k_trans_per_m = 0.05;    // translation std per metre travelled [m/m]
  double k_trans_per_rad = 0.01;  // translation std per radian turned [m/rad]
  double k_rot_per_rad = 0.05;    // rotation std per radian turned [rad/rad]
  double k_rot_per_m = 0.01;      // rotation std per metre travelled [rad/m]
  double drift_rate_std = 0.01;   // initial heading drift rate std [rad/m]
  double drift_walk_std = 0.002;  // drift rate random walk [rad/m per sqrt(m)]

  template <class V>
  void Visit(V& v) {
    v("k_trans_per_m", k_trans_per_m);
    v("k_trans_per_rad", k_trans_per_rad);
    v("k_rot_per_rad", k_rot_per_rad);
    v("k_rot_per_m", k_rot_per_m);
    v("drift_rate_std", drift_rate_std);
    v("drift_walk_std", drift_walk_std);
  }
  std::string Validate() const;

  // "default" or "harsh"; throws std::invalid_argument otherwise.
  static OdometryNoiseOptions Level(const std::string& level);
};

// Corrupts a sequence of true poses (x, y, theta). Output has the same length; out[0] = truth[0].
std::vector<Eigen::Vector3d> CorruptOdometry(const std::vector<Eigen::Vector3d>& truth,
                                             const OdometryNoiseOptions& options, uint64_t seed);

}  // namespace monitor_map

#endif  // MONITOR_MAP_ODOMETRY_NOISE_H_
