<?xml version="1.0"?>
<package format="2">
  <name>monitor_sarfid</name>
  <version>0.1.0</version>
  <description>
    ROS-free SARFID core of the MONITOR stack: 3D tag localization from the phase of UHF-RFID reads
    along a synthetic aperture (matching function, coarse grid + PSO + refinement, uncertainty from
    the peak curvature), the incremental tag solver, the sarfid_offline tool and benchmarks.
  </description>
  <maintainer email="dev@monitor-robotics.example">MONITOR developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>monitor_common</depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <test_depend>gtest</test_depend>
</package>
