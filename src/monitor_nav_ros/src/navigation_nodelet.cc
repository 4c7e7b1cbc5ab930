// Navigation nodelet: goals from /move_base_simple/goal (geometry_msgs/PoseStamped, map frame)
// through monitor_nav::Navigator on /map, or the inventory route of `node/route_file` (started by
// route/start, std_msgs/Empty, or at once with node/autostart_route) through
// monitor_nav::RouteFollower. Pose from tf map -> base_link,
// obstacles from /scan, the safety layer's state from safety_status (a route follower held by an
// obstacle at the footprint backs off and re-plans). Publishes the command on cmd_vel_in (the
// safety layer's input), the plan on navigation/plan (nav_msgs/Path), the status on
// navigation/status (std_msgs/String:
// "<status>: <message>", latched); navigation/cancel (std_msgs/Empty) cancels. Callbacks and the
// timer run on one thread (the nodelet's single-threaded callback queue), so there are no locks.
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/Empty.h>
#include <std_msgs/String.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <pluginlib/class_list_macros.hpp>

#include <cmath>
#include <memory>

#include "monitor_nav/navigator.h"
#include "monitor_nav/route.h"
#include "monitor_nav/route_follower.h"
#include "monitor_nav_ros/navigation_nodelet_options.h"
#include "monitor_ros_common/ros_params.h"

namespace monitor_nav_ros {

namespace {

double Yaw(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

}  // namespace

class NavigationNodelet : public nodelet::Nodelet {
 public:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    const std::string who = getName();
    if (!monitor_ros_common::LoadOptionsOrShutdown(ros::NodeHandle(pnh, "node"), who, &node_) ||
        !monitor_ros_common::LoadOptionsOrShutdown(ros::NodeHandle(pnh, "navigator"), who,
                                                   &nav_options_) ||
        !monitor_ros_common::LoadOptionsOrShutdown(ros::NodeHandle(pnh, "route_follower"), who,
                                                   &route_options_)) {
      return;
    }
    if (!node_.route_file.empty()) {
      try {
        route_ = monitor_nav::LoadRoute(node_.route_file);
        if (node_.route_rounds > 0) route_.rounds = node_.route_rounds;
        have_route_ = true;
      } catch (const monitor_nav::RouteError& e) {
        monitor_ros_common::ReportFatalParamError(who, e.what());
        return;
      }
    }
    navigator_ = std::make_unique<monitor_nav::Navigator>(nav_options_);
    tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_);
    cmd_pub_ = nh.advertise<geometry_msgs::Twist>("cmd_vel_in", 10);
    plan_pub_ = nh.advertise<nav_msgs::Path>("navigation/plan", 1, true);
    status_pub_ = nh.advertise<std_msgs::String>("navigation/status", 10, true);
    map_sub_ = nh.subscribe("map", 1, &NavigationNodelet::OnMap, this);
    scan_sub_ = nh.subscribe("scan", 5, &NavigationNodelet::OnScan, this);
    goal_sub_ = nh.subscribe("move_base_simple/goal", 5, &NavigationNodelet::OnGoal, this);
    cancel_sub_ = nh.subscribe("navigation/cancel", 5, &NavigationNodelet::OnCancel, this);
    route_sub_ = nh.subscribe("route/start", 5, &NavigationNodelet::OnRouteStart, this);
    safety_sub_ = nh.subscribe("safety_status", 10, &NavigationNodelet::OnSafetyStatus, this);
    timer_ = nh.createTimer(ros::Duration(1.0 / node_.rate_hz), &NavigationNodelet::OnTimer, this);
    PublishStatus("idle", "");
  }

 private:
  void OnMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
    map_ = monitor_map::OccupancyGrid();
    map_.width = static_cast<int>(msg->info.width);
    map_.height = static_cast<int>(msg->info.height);
    map_.resolution_m = msg->info.resolution;
    map_.origin_x_m = msg->info.origin.position.x;
    map_.origin_y_m = msg->info.origin.position.y;
    map_.origin_yaw_rad = Yaw(msg->info.origin.orientation);
    map_.data.assign(msg->data.begin(), msg->data.end());
    if (map_.width <= 0 || map_.height <= 0 || !(map_.resolution_m > 0.0) ||
        map_.data.size() != static_cast<size_t>(map_.width) * map_.height) {
      NODELET_ERROR("navigation: map ignored: empty or inconsistent grid");
      return;
    }
    navigator_->SetMap(map_);
    have_map_ = true;
  }

  bool Pose(monitor_nav::Pose2d* pose) {
    try {
      const auto t = tf_buffer_->lookupTransform(node_.map_frame, node_.base_frame, ros::Time(0));
      if (!t.header.stamp.isZero() &&
          (ros::Time::now() - t.header.stamp).toSec() > node_.tf_timeout_s) {
        return false;
      }
      *pose = {t.transform.translation.x, t.transform.translation.y, Yaw(t.transform.rotation)};
      return true;
    } catch (const tf2::TransformException&) {
      return false;
    }
  }

  void OnScan(const sensor_msgs::LaserScan::ConstPtr& scan) {
    geometry_msgs::TransformStamped t_map, t_base;
    try {
      t_map = tf_buffer_->lookupTransform(node_.map_frame, scan->header.frame_id, ros::Time(0));
      t_base = tf_buffer_->lookupTransform(node_.base_frame, scan->header.frame_id, ros::Time(0));
    } catch (const tf2::TransformException& e) {
      NODELET_WARN_THROTTLE(5.0, "navigation: scan dropped: %s", e.what());
      return;
    }
    scan_.ends_map.clear();
    scan_.hit.clear();
    points_base_.clear();
    have_scan_ = true;
    scan_.origin_map = {t_map.transform.translation.x, t_map.transform.translation.y};
    const double ym = Yaw(t_map.transform.rotation), yb = Yaw(t_base.transform.rotation);
    for (size_t i = 0; i < scan->ranges.size(); ++i) {
      double r = scan->ranges[i];
      const bool hit = std::isfinite(r) && r >= scan->range_min && r <= scan->range_max;
      if (!hit) {
        // NaN: no information at all; -inf (REP 117) or below range_min: too close to measure,
        // nothing to clear along the beam. +inf and beyond range_max: a clear beam.
        if (std::isnan(r) || r < scan->range_min) continue;
        r = scan->range_max;
      }
      const double a = scan->angle_min + i * scan->angle_increment;
      scan_.ends_map.push_back(scan_.origin_map +
                               r * Eigen::Vector2d(std::cos(ym + a), std::sin(ym + a)));
      scan_.hit.push_back(hit);
      if (hit) {
        points_base_.push_back(
            Eigen::Vector2d(t_base.transform.translation.x, t_base.transform.translation.y) +
            r * Eigen::Vector2d(std::cos(yb + a), std::sin(yb + a)));
      }
    }
  }

  // The safety layer's state (latched, on change): tells the route follower whether a stop is an
  // obstacle at the footprint (back off and re-plan) or something to wait out.
  void OnSafetyStatus(const std_msgs::String::ConstPtr& msg) {
    monitor_nav::SafetyState state;
    if (monitor_nav::SafetyStateFromStatus(msg->data, &state)) {
      safety_state_ = state;
      have_safety_state_ = true;
    } else {
      NODELET_WARN_THROTTLE(5.0, "navigation: unknown safety_status '%s'", msg->data.c_str());
    }
  }

  void OnGoal(const geometry_msgs::PoseStamped::ConstPtr& msg) {
    route_follower_.reset();
    route_started_ = true;  // a goal takes over from a pending autostart
    monitor_nav::Pose2d pose;
    if (!Pose(&pose)) {
      PublishHeldStatus("rejected", "no pose of " + node_.base_frame + " in " + node_.map_frame);
      return;
    }
    if (!msg->header.frame_id.empty() && msg->header.frame_id != node_.map_frame) {
      PublishHeldStatus("rejected",
                        "goal frame " + msg->header.frame_id + " is not " + node_.map_frame);
      return;
    }
    navigator_->SetGoal({msg->pose.position.x, msg->pose.position.y, Yaw(msg->pose.orientation)},
                        pose);
    hold_status_ = false;
    PublishFeedback();
    PublishPlan(navigator_->plan());
  }

  void OnCancel(const std_msgs::Empty::ConstPtr&) {
    navigator_->Cancel();
    if (route_follower_) {
      route_follower_.reset();
      PublishHeldStatus("canceled", "route");
    } else {
      hold_status_ = false;
      PublishFeedback();
    }
    cmd_pub_.publish(geometry_msgs::Twist());
  }

  void OnRouteStart(const std_msgs::Empty::ConstPtr&) {
    route_started_ = true;
    if (!have_route_) {
      PublishHeldStatus("rejected", "no route_file");
      return;
    }
    if (!have_map_) {
      PublishHeldStatus("aborted", "no map");
      return;
    }
    navigator_->Cancel();
    route_follower_ = std::make_unique<monitor_nav::RouteFollower>(route_, route_options_, map_);
    route_follower_->Start();
    hold_status_ = false;
  }

  void OnTimer(const ros::TimerEvent& ev) {
    monitor_nav::Pose2d pose;
    const bool have_pose = Pose(&pose);
    const double t = ev.current_real.toSec();
    if (node_.autostart_route && !route_started_ && have_map_ && have_scan_ && have_pose) {
      NODELET_INFO("navigation: autostart of %s (%d rounds)", node_.route_file.c_str(),
                   route_.rounds);
      OnRouteStart(nullptr);
    }
    monitor_nav::VelocityCommand cmd;
    if (route_follower_) {
      if (have_safety_state_) route_follower_->SetSafetyState(safety_state_);
      if (have_pose) cmd = route_follower_->Update(t, pose, scan_, points_base_);
      const auto& fb = route_follower_->feedback();
      PublishStatus(std::string("route ") + monitor_nav::RouteStateName(fb.state), fb.message);
      route_follower_->SetCurrentVelocity(cmd);
      if (fb.state == monitor_nav::RouteState::kFinished ||
          fb.state == monitor_nav::RouteState::kFailed) {
        route_follower_.reset();
        hold_status_ = true;  // "route finished" / "route failed" stays on the latched topic
      }
    } else {
      const auto before = navigator_->plan().size();
      if (have_pose) cmd = navigator_->Update(t, pose, scan_);
      navigator_->SetCurrentVelocity(cmd);
      if (!hold_status_) PublishFeedback();
      if (navigator_->plan().size() != before) PublishPlan(navigator_->plan());
      if (!monitor_nav::IsTerminal(navigator_->feedback().status) &&
          navigator_->feedback().status != monitor_nav::NavStatus::kIdle && !have_pose) {
        NODELET_WARN_THROTTLE(5.0, "navigation: no pose, holding still");
      }
    }
    if (cmd.v_m_s != 0.0 || cmd.w_rad_s != 0.0 || was_moving_) {
      geometry_msgs::Twist out;
      out.linear.x = cmd.v_m_s;
      out.angular.z = cmd.w_rad_s;
      cmd_pub_.publish(out);
    }
    was_moving_ = cmd.v_m_s != 0.0 || cmd.w_rad_s != 0.0;
  }

  void PublishFeedback() {
    const auto& fb = navigator_->feedback();
    PublishStatus(monitor_nav::NavStatusName(fb.status), fb.message);
  }

  // A status of the nodelet's own (a route's end, a rejected request): it stays on the latched
  // topic, instead of the idle navigator's, until the next goal or route.
  void PublishHeldStatus(const std::string& status, const std::string& message) {
    hold_status_ = true;
    PublishStatus(status, message);
  }

  void PublishStatus(const std::string& status, const std::string& message) {
    const std::string text =
        message.empty() || message == status ? status : status + ": " + message;
    if (text == last_status_) return;
    std_msgs::String msg;
    msg.data = text;
    status_pub_.publish(msg);
    last_status_ = text;
  }

  void PublishPlan(const std::vector<Eigen::Vector2d>& plan) {
    nav_msgs::Path path;
    path.header.stamp = ros::Time::now();
    path.header.frame_id = node_.map_frame;
    for (const auto& p : plan) {
      geometry_msgs::PoseStamped ps;
      ps.header = path.header;
      ps.pose.position.x = p.x();
      ps.pose.position.y = p.y();
      ps.pose.orientation.w = 1.0;
      path.poses.push_back(ps);
    }
    plan_pub_.publish(path);
  }

  NavigationNodeOptions node_;
  monitor_nav::NavigatorOptions nav_options_;
  monitor_nav::RouteFollowerOptions route_options_;
  monitor_nav::InventoryRoute route_;
  bool have_route_ = false, have_map_ = false, was_moving_ = false;
  bool have_scan_ = false, route_started_ = false;  // a scan arrived; a route was started
  bool hold_status_ = false;  // the last status is the nodelet's own: not overwritten by the
                              // navigator's until the next goal or route (PublishHeldStatus)
  monitor_map::OccupancyGrid map_;
  std::unique_ptr<monitor_nav::Navigator> navigator_;
  std::unique_ptr<monitor_nav::RouteFollower> route_follower_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  monitor_nav::ScanMap scan_;
  std::vector<Eigen::Vector2d> points_base_;
  ros::Publisher cmd_pub_, plan_pub_, status_pub_;
  ros::Subscriber map_sub_, scan_sub_, goal_sub_, cancel_sub_, route_sub_, safety_sub_;
  monitor_nav::SafetyState safety_state_ = monitor_nav::SafetyState::kClear;
  bool have_safety_state_ = false;
  ros::Timer timer_;
  std::string last_status_;
};

}  // namespace monitor_nav_ros

PLUGINLIB_EXPORT_CLASS(monitor_nav_ros::NavigationNodelet, nodelet::Nodelet)
