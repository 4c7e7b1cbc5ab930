<?xml version="1.0"?>
<package format="2">
  <name>monitor_rfid_reader_ros</name>
  <version>0.1.0</version>
  <description>
    ROS layer of the Impinj R700 driver: the reader nodelet (monitor_rfid_reader core ->
    monitor_msgs/RfidReadArray on rfid/reads, diagnostics with the clock offset, drift and residual
    and the stream counters) and the replay nodelet (a reads CSV -> the same messages).
  </description>
  <maintainer email="dev@monitor-robotics.example">MONITOR developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>monitor_common</depend>
  <depend>monitor_ros_common</depend>
  <depend>monitor_rfid_reader</depend>
  <depend>monitor_msgs</depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>diagnostic_updater</depend>
  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
