// The first message a subscriber connecting now receives on a latched std_msgs/String topic: what a
// late user (rviz, a round recorder started late) sees. Shared by the navigation rostests.
#ifndef MONITOR_NAV_ROS_TEST_LATCHED_STRING_H_
#define MONITOR_NAV_ROS_TEST_LATCHED_STRING_H_

#include <ros/ros.h>
#include <std_msgs/String.h>

#include <memory>
#include <mutex>
#include <string>
#include <utility>

namespace monitor_nav_ros_test {

// "" when no message came within wall_s seconds of wall time. The caller's spinner (an
// AsyncSpinner) delivers the message.
inline std::string FirstLatchedString(ros::NodeHandle& nh, const std::string& topic,
                                      double wall_s) {
  auto first = std::make_shared<std::pair<std::mutex, std::string>>();
  ros::Subscriber late =
      nh.subscribe<std_msgs::String>(topic, 1, [first](const std_msgs::String::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(first->first);
        if (first->second.empty()) first->second = m->data;
      });
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(wall_s);
  std::string got;
  while (got.empty() && ros::ok() && ros::WallTime::now() < end) {
    ros::WallDuration(0.02).sleep();
    std::lock_guard<std::mutex> lock(first->first);
    got = first->second;
  }
  late.shutdown();
  return got;
}

}  // namespace monitor_nav_ros_test

#endif  // MONITOR_NAV_ROS_TEST_LATCHED_STRING_H_
