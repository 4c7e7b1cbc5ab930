// Options of the odometry nodelet (ROS-free): its own keys, the RGB-D odometry's under odometry/
// and the fusion's under fusion/. Shipped as params/odometry_fusion.yaml (node keys and fusion/)
// plus params/rgbd_odometry.yaml loaded into odometry/.
#ifndef MONITOR_VO_ROS_NODE_OPTIONS_H_
#define MONITOR_VO_ROS_NODE_OPTIONS_H_

#include <cmath>
#include <string>

#include "monitor_common/options.h"
#include "monitor_vo/odometry_fusion.h"
#include "monitor_vo/rgbd_odometry.h"

namespace monitor_vo_ros {

struct OdometryNodeOptions {
  std::string odom_frame = "odom";       // frame of /odom, parent of the published tf
  std::string base_frame = "base_link";  // child frame of /odom
  bool publish_tf = true;                // publish tf odom -> base_link
  bool use_t265 = true;                  // fuse /t265/odom/sample
  bool use_wheels = true;                // fuse /wheel/odom
  double t265_unit_covariance = 0.01;  // T265 pose covariance at confidence 3 (x10 per level lost)
  double depth_scale = 1000.0;         // 16UC1 / mono16 depth units per metre (realsense: mm)
  double tf_timeout_s = 0.1;           // bounded wait for the base -> camera transform [s]
  int sync_queue_size = 10;            // ApproximateTime queue size
  monitor_vo::RgbdOdometryOptions odometry;
  monitor_vo::OdometryFusionOptions fusion;

  template <class V>
  void Visit(V& v) {
    v("odom_frame", odom_frame);
    v("base_frame", base_frame);
    v("publish_tf", publish_tf);
    v("use_t265", use_t265);
    v("use_wheels", use_wheels);
    v("t265_unit_covariance", t265_unit_covariance);
    v("depth_scale", depth_scale);
    v("tf_timeout_s", tf_timeout_s);
    v("sync_queue_size", sync_queue_size);
    v("odometry", odometry);
    v("fusion", fusion);
  }
  std::string Validate() const {
    return monitor_common::Check()
        .NotEmpty("odom_frame", odom_frame)
        .NotEmpty("base_frame", base_frame)
        .Positive("t265_unit_covariance", t265_unit_covariance)
        .Positive("depth_scale", depth_scale)
        .Positive("tf_timeout_s", tf_timeout_s)
        .InRange("sync_queue_size", sync_queue_size, 1, 1000)
        .Nested("odometry", odometry.Validate())
        .Nested("fusion", fusion.Validate())
        .error();
  }
};

// T265 tracker confidence (0..3) from the pose covariance realsense-ros publishes
// (unit * 10^(3 - confidence)).
inline int T265Confidence(double pose_covariance, double unit_covariance) {
  if (!(pose_covariance > 0)) return 3;
  const double levels = std::log10(pose_covariance / unit_covariance);
  const int confidence = 3 - static_cast<int>(std::lround(levels));
  return confidence < 0 ? 0 : (confidence > 3 ? 3 : confidence);
}

}  // namespace monitor_vo_ros

#endif  // MONITOR_VO_ROS_NODE_OPTIONS_H_
