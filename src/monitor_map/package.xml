<?xml version="1.0"?>
<package format="2">
  <name>monitor_map</name>
  <version>0.1.0</version>
  <description>
    ROS-free 2D map core of the MONITOR stack: occupancy grid, map_server YAML + PGM/PNG load and
    save (trinary, scale and raw modes), CARMEN log reader, and the offline tools grid_from_poses and
    carmen_noisy_odom.
  </description>
  <maintainer email="dev@monitor-robotics.example">MONITOR developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>monitor_common</depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <depend>libopencv-dev</depend>
  <depend>zlib</depend>
  <test_depend>gtest</test_depend>
</package>
