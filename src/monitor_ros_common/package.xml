<?xml version="1.0"?>
<package format="2">
  <name>monitor_ros_common</name>
  <version>0.1.0</version>
  <description>
    ROS layer shared by the MONITOR nodelets: rosparam loading onto the cores' options structs (unknown
    or invalid keys stop the node with one line), and conversions between ROS and Eigen types.
  </description>
  <maintainer email="dev@monitor-robotics.example">MONITOR developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>monitor_common</depend>
  <depend>roscpp</depend>
  <depend>geometry_msgs</depend>
  <depend>tf2_eigen</depend>
  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
</package>
