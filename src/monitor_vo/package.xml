<?xml version="1.0"?>
<package format="2">
  <name>monitor_vo</name>
  <version>0.1.0</version>
  <description>
    ROS-free RGB-D feature odometry (frame-to-map with keyframes, PnP RANSAC and a robust
    Gauss-Newton refinement) and the EKF that fuses it with T265-like and wheel odometry; the
    rgbd_odometry_offline tool and the bench_vo benchmark.
  </description>
  <maintainer email="dev@monitor-robotics.example">MONITOR developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>monitor_common</depend>
  <build_depend>eigen</build_depend>
  <depend>libopencv-dev</depend>
  <test_depend>gtest</test_depend>
</package>
