<launch>
  <!-- The robot model with the arms turning, standing at the map origin (no simulator): what
       `make demo` shows until the simulated inventory round exists. -->
  <arg name="arm_mode" default="rotating"/>
  <arg name="rviz" default="true"/>
  <include file="$(dirname)/description.launch">
    <arg name="arm_mode" value="$(arg arm_mode)"/>
    <arg name="rviz" value="$(arg rviz)"/>
  </include>
  <node pkg="tf2_ros" type="static_transform_publisher" name="map_to_odom" args="0 0 0 0 0 0 map odom"/>
  <node pkg="tf2_ros" type="static_transform_publisher" name="odom_to_base" args="0 0 0 0 0 0 odom base_link"/>
</launch>
