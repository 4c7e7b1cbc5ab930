// Differential-drive odometry motion model (Thrun, Burgard, Fox, Probabilistic Robotics, table
// 5.6) as ROS amcl implements it. The odometry step from pose a to pose b is decomposed into
// rot1, trans, rot2; each particle moves by a sample of the noisy step:
//   diff-corrected (ROS "diff-corrected"): the alphas scale variances,
//     std(rot1) = sqrt(a1 rot1'^2 + a2 trans^2), std(trans) = sqrt(a3 trans^2 + a4 (rot1'^2 +
//     rot2'^2)), std(rot2) = sqrt(a1 rot2'^2 + a2 trans^2), with rot' the rotation folded to
//     [0, pi/2] so that driving backwards is not a half-turn;
//   diff (ROS "diff", the original with the book's typo): the alphas scale standard deviations,
//     std(rot1) = a1 |rot1'| + a2 trans, std(trans) = a3 trans + a4 (|rot1'| + |rot2'|), ...
// rot1 is 0 when trans < 1 cm (turning in place).
#ifndef MONITOR_AMCL_MOTION_MODEL_H_
#define MONITOR_AMCL_MOTION_MODEL_H_

#include <cstdint>
#include <random>

#include <Eigen/Core>

namespace monitor_amcl {

struct OdometryStep {
  double rot1 = 0.0, trans = 0.0, rot2 = 0.0;
  double rot1_noise = 0.0, rot2_noise = 0.0;  // folded rotations used in the noise terms
};

// Decomposes the odometry step a -> b (x, y, theta in the odom frame).
OdometryStep DecomposeOdometry(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

struct MotionNoise {
  bool corrected = true;  // diff-corrected
  double alpha1 = 0.2, alpha2 = 0.2, alpha3 = 0.2, alpha4 = 0.2;
};

// Standard deviations of (rot1, trans, rot2) for a step.
Eigen::Vector3d MotionStd(const OdometryStep& step, const MotionNoise& noise);

// Fast standard normal samples: inverse-CDF table (4096 quantiles, linear interpolation) driven
// by a 64-bit Mersenne twister, two samples per draw; the tails are cut at about 3.7 sigma (the
// 1/8192 quantile), which a motion model does not miss. Deterministic for a seed.
class NormalSampler {
 public:
  explicit NormalSampler(uint64_t seed) : rng_(seed) {}
  double operator()();

 private:
  std::mt19937_64 rng_;
  uint64_t bits_ = 0;
  bool have_half_ = false;
};

// Moves a particle pose (x, y, theta in the map frame) by a noisy sample of the step.
Eigen::Vector3d SampleMotion(const Eigen::Vector3d& pose, const OdometryStep& step,
                             const Eigen::Vector3d& std, NormalSampler* normal);

}  // namespace monitor_amcl

#endif  // MONITOR_AMCL_MOTION_MODEL_H_
