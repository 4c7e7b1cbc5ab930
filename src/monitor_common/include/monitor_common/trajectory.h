// Stamped SE(3) poses: TUM trajectory files ("t tx ty tz qx qy qz qw", '#' comments) and
// interpolation (linear in position, slerp in rotation).
#ifndef MONITOR_COMMON_TRAJECTORY_H_
#define MONITOR_COMMON_TRAJECTORY_H_

#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace monitor_common {

struct StampedPose {
  double t_s = 0.0;
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
};

// Poses sorted by time (strictly increasing after Load/Add; equal stamps are rejected).
class Trajectory {
 public:
  // Throws InputError naming file and line on a malformed line, a non-unit quaternion (|q| off by
  // more than 1e-3), a non-finite value or a time that does not increase.
  static Trajectory LoadTum(const std::string& path);
  // Writes atomically, 9 significant digits after the point for times, 6 for lengths.
  void SaveTum(const std::string& path) const;

  // Appends; returns false (and keeps nothing) when t_s is not after the last pose.
  bool Add(double t_s, const Eigen::Isometry3d& T_world_body);

  // Interpolated pose at t_s; false when t_s is outside [front, back] by more than
  // `max_extrapolation_s` (then the nearest end pose is used within that margin).
  bool Interpolate(double t_s, Eigen::Isometry3d* T_world_body,
                   double max_extrapolation_s = 0.0) const;

  const std::vector<StampedPose>& poses() const { return poses_; }
  bool empty() const { return poses_.empty(); }
  size_t size() const { return poses_.size(); }
  double start_time() const { return poses_.front().t_s; }
  double end_time() const { return poses_.back().t_s; }

 private:
  std::vector<StampedPose> poses_;
};

// Pose between a and b at fraction s in [0, 1].
Eigen::Isometry3d InterpolatePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double s);

}  // namespace monitor_common

#endif  // MONITOR_COMMON_TRAJECTORY_H_
