#include "monitor_amcl_ros/laser_geometry_2d.h"

#include <cmath>

namespace monitor_amcl_ros {

LaserMount2D MountFromTransform(const Eigen::Isometry3d& T) {
  LaserMount2D m;
  const Eigen::Matrix3d R = T.rotation();
  const Eigen::Vector3d x = R.col(0), z = R.col(2);
  m.T_base_laser = {T.translation().x(), T.translation().y(), std::atan2(x.y(), x.x())};
  m.upside_down = z.z() < 0.0;
  m.level = std::abs(z.z()) > std::cos(10.0 * M_PI / 180.0);
  return m;
}

Eigen::Vector3d Planar(const Eigen::Isometry3d& T) {
  const Eigen::Vector3d x = T.rotation().col(0);
  return {T.translation().x(), T.translation().y(), std::atan2(x.y(), x.x())};
}

std::string AmclNodeOptions::Validate() const {
  const std::string filter_error = filter.Validate();
  if (!filter_error.empty()) return filter_error;
  return monitor_common::Check()
      .NotEmpty("global_frame_id", global_frame_id)
      .NotEmpty("odom_frame_id", odom_frame_id)
      .NotEmpty("base_frame_id", base_frame_id)
      .NonNegative("transform_tolerance", transform_tolerance)
      .NonNegative("save_pose_rate", save_pose_rate)
      .NonNegative("tf_timeout", tf_timeout)
      .That(scan_queue_size >= 1, "scan_queue_size", "must be >= 1")
      .error();
}

}  // namespace monitor_amcl_ros
