<?xml version="1.0"?>
<package format="2">
  <name>monitor_amcl</name>
  <version>0.1.0</version>
  <description>
    ROS-free adaptive Monte Carlo localization on a 2D occupancy grid (likelihood-field and beam
    models, odometry motion model, KLD sampling, augmented MCL), the amcl_offline tool on CARMEN
    logs, and a side-by-side benchmark against MRPT's CMonteCarloLocalization2D.
  </description>
  <maintainer email="dev@monitor-robotics.example">MONITOR developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>monitor_common</depend>
  <depend>monitor_map</depend>
  <depend>eigen</depend>
  <build_depend>libmrpt-dev</build_depend>
  <test_depend>gtest</test_depend>
</package>
