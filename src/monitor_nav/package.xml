<?xml version="1.0"?>
<package format="2">
  <name>monitor_nav</name>
  <version>0.1.0</version>
  <description>
    ROS-free navigation core of the MONITOR robot: footprint and safety layer (slow-down / stop zones
    from the LIDAR), costmap with ray-traced clearing and inflation, A* global planner, pure-pursuit
    local controller with obstacle checks and recovery, inventory route files and shelf following.
  </description>
  <maintainer email="dev@monitor-robotics.example">MONITOR developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>monitor_common</depend>
  <depend>monitor_map</depend>
  <depend>yaml-cpp</depend>
  <depend>monitor_sim</depend>
  <test_depend>gtest</test_depend>
</package>
