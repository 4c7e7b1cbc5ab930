<?xml version="1.0"?>
<package format="2">
  <name>monitor_description</name>
  <version>0.1.0</version>
  <description>
    The MONITOR robot model: URDF generated from params/robot.yaml (monitor_common/generate_urdf),
    robot_state_publisher, the arm joint publisher nodelet for the two rotating arms, and the rviz
    configuration.
  </description>
  <maintainer email="dev@monitor-robotics.example">MONITOR developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>monitor_common</depend>
  <depend>monitor_ros_common</depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>sensor_msgs</depend>
  <depend>diagnostic_updater</depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>rviz</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>tf2_ros</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
