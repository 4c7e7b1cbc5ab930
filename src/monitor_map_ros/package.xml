<?xml version="1.0"?>
<package format="2">
  <name>monitor_map_ros</name>
  <version>0.1.0</version>
  <description>
    Map server and map saver nodelets on the monitor_map core: /map (latched), /map_metadata and
    the static_map service from a map_server YAML, and a saver writing /map in the same format.
  </description>
  <maintainer email="dev@monitor-robotics.example">MONITOR developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>monitor_common</depend>
  <depend>monitor_map</depend>
  <depend>monitor_ros_common</depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>nav_msgs</depend>
  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
