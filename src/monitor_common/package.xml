<?xml version="1.0"?>
<package format="2">
  <name>monitor_common</name>
  <version>0.1.0</version>
  <description>
    ROS-free core shared by the MONITOR stack: options structs and their YAML loader, CSV and TUM
    trajectory I/O, atomic file writes, SE(3) interpolation, and the robot geometry (antenna pose from
    base pose and arm angle, URDF generation).
  </description>
  <maintainer email="dev@monitor-robotics.example">MONITOR developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>eigen</build_depend>
  <build_depend>yaml-cpp</build_depend>
  <test_depend>gtest</test_depend>
</package>
