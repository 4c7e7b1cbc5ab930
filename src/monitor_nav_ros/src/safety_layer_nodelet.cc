// Safety layer nodelet: cmd_vel_in (geometry_msgs/Twist, from navigation or teleoperation) ->
// monitor_nav::SafetyLayer with the obstacle points of /scan -> cmd_vel at rate_hz. Publishes the
// state and reason on safety_status (std_msgs/String, "<state>: <reason>") and on /diagnostics.
// Optional localization_ok (std_msgs/Bool): false, or older than localization_timeout_s when that
// is > 0, stops the robot. Scans in another frame than base_frame are transformed with the latest
// tf (laser_link is fixed on the base); a scan that cannot be transformed counts as missing.
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/Twist.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/Bool.h>
#include <std_msgs/String.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <pluginlib/class_list_macros.hpp>

#include <cmath>
#include <memory>
#include <mutex>

#include "monitor_nav/safety_layer.h"
#include "monitor_nav_ros/safety_nodelet_options.h"
#include "monitor_ros_common/ros_params.h"

namespace monitor_nav_ros {

class SafetyLayerNodelet : public nodelet::Nodelet {
 public:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    if (!monitor_ros_common::LoadOptionsOrShutdown(pnh, getName(), &options_)) return;
    layer_ = std::make_unique<monitor_nav::SafetyLayer>(options_.safety);
    tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_);
    diagnostics_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh);
    diagnostics_->setHardwareID("safety_layer");
    diagnostics_->add("safety layer", this, &SafetyLayerNodelet::Diagnose);
    cmd_pub_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", 10);
    status_pub_ = nh.advertise<std_msgs::String>("safety_status", 10, true);
    scan_sub_ = nh.subscribe("scan", 5, &SafetyLayerNodelet::OnScan, this);
    cmd_sub_ = nh.subscribe("cmd_vel_in", 10, &SafetyLayerNodelet::OnCommand, this);
    loc_sub_ = nh.subscribe("localization_ok", 10, &SafetyLayerNodelet::OnLocalization, this);
    timer_ =
        nh.createTimer(ros::Duration(1.0 / options_.rate_hz), &SafetyLayerNodelet::OnTimer, this);
  }

 private:
  void OnScan(const sensor_msgs::LaserScan::ConstPtr& scan) {
    double tx = 0.0, ty = 0.0, yaw = 0.0;
    if (!scan->header.frame_id.empty() && scan->header.frame_id != options_.base_frame) {
      try {
        const auto t =
            tf_buffer_->lookupTransform(options_.base_frame, scan->header.frame_id, ros::Time(0));
        tx = t.transform.translation.x;
        ty = t.transform.translation.y;
        const auto& q = t.transform.rotation;
        yaw = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
      } catch (const tf2::TransformException& e) {
        NODELET_WARN_THROTTLE(5.0, "safety layer: scan dropped: %s", e.what());
        return;
      }
    }
    std::vector<Eigen::Vector2d> points;
    points.reserve(scan->ranges.size());
    const double c = std::cos(yaw), s = std::sin(yaw);
    for (size_t i = 0; i < scan->ranges.size(); ++i) {
      const double r = scan->ranges[i];
      // NaN / inf / out-of-range readings are no returns.
      if (!std::isfinite(r) || r < scan->range_min || r > scan->range_max) continue;
      const double a = scan->angle_min + i * scan->angle_increment;
      const double lx = r * std::cos(a), ly = r * std::sin(a);
      points.push_back({tx + c * lx - s * ly, ty + s * lx + c * ly});
    }
    std::lock_guard<std::mutex> lock(mutex_);
    points_ = std::move(points);
    scan_stamp_ = scan->header.stamp.isZero() ? ros::Time::now() : scan->header.stamp;
    have_scan_ = true;
  }

  void OnCommand(const geometry_msgs::Twist::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    command_ = {msg->linear.x, msg->angular.z};
    command_stamp_ = ros::Time::now();
  }

  void OnLocalization(const std_msgs::Bool::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    localization_ok_ = msg->data;
    localization_stamp_ = ros::Time::now();
  }

  void OnTimer(const ros::TimerEvent&) {
    const ros::Time now = ros::Time::now();
    monitor_nav::SafetyResult result;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      monitor_nav::VelocityCommand cmd;
      if (!command_stamp_.isZero() &&
          (now - command_stamp_).toSec() <= options_.command_timeout_s) {
        cmd = command_;
      }
      const double age =
          have_scan_ ? (now - scan_stamp_).toSec() : std::numeric_limits<double>::infinity();
      bool loc_ok = localization_ok_;
      if (options_.localization_timeout_s > 0.0 &&
          (localization_stamp_.isZero() ||
           (now - localization_stamp_).toSec() > options_.localization_timeout_s)) {
        loc_ok = false;
      }
      result = layer_->Filter(cmd, points_, age, loc_ok);
    }
    geometry_msgs::Twist out;
    out.linear.x = result.command.v_m_s;
    out.angular.z = result.command.w_rad_s;
    cmd_pub_.publish(out);
    const std::string status = std::string(monitor_nav::SafetyStateName(result.state)) +
                               (result.reason.empty() ? "" : ": " + result.reason);
    if (status != last_status_) {
      std_msgs::String msg;
      msg.data = status;
      status_pub_.publish(msg);
      last_status_ = status;
    }
    last_result_ = result;
    diagnostics_->update();
  }

  void Diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
    using diagnostic_msgs::DiagnosticStatus;
    const auto level =
        monitor_nav::IsStopped(last_result_.state) ? DiagnosticStatus::WARN : DiagnosticStatus::OK;
    status.summary(level, last_status_);
    status.add("min clearance [m]", last_result_.min_clearance_m);
  }

  SafetyNodeletOptions options_;
  std::unique_ptr<monitor_nav::SafetyLayer> layer_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  ros::Publisher cmd_pub_, status_pub_;
  ros::Subscriber scan_sub_, cmd_sub_, loc_sub_;
  ros::Timer timer_;
  std::mutex mutex_;
  std::vector<Eigen::Vector2d> points_;
  ros::Time scan_stamp_, command_stamp_, localization_stamp_;
  bool have_scan_ = false, localization_ok_ = true;
  monitor_nav::VelocityCommand command_;
  monitor_nav::SafetyResult last_result_;
  std::string last_status_;
};

}  // namespace monitor_nav_ros

PLUGINLIB_EXPORT_CLASS(monitor_nav_ros::SafetyLayerNodelet, nodelet::Nodelet)
