<?xml version="1.0"?>
<package format="2">
  <name>monitor_sim</name>
  <version>0.1.0</version>
  <description>
    ROS-free simulator core of the MONITOR stack: shop scenarios, differential-drive motion, the
    UHF-RFID reader model (Impinj R700, ETSI, rotating antennas, multipath), T265, wheel odometry and
    2D LIDAR models, the ground-truth map; and the sim_export tool that writes the offline datasets.
  </description>
  <maintainer email="dev@monitor-robotics.example">MONITOR developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>monitor_common</depend>
  <build_depend>eigen</build_depend>
  <build_depend>yaml-cpp</build_depend>
  <build_depend>libmrpt-opengl-dev</build_depend>
  <build_depend>libopencv-dev</build_depend>
  <test_depend>gtest</test_depend>
</package>
