<?xml version="1.0"?>
<package format="2">
  <name>monitor_msgs</name>
  <version>0.1.0</version>
  <description>Messages of the MONITOR stack: RFID reads and SARFID tag estimates.</description>
  <maintainer email="dev@monitor-robotics.example">MONITOR developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
