<launch>
  <!-- The MONITOR robot model: robot_description generated from params/robot.yaml, robot_state_publisher,
       the arm joint publisher (rotating | fixed | encoder) and, optionally, rviz with the saved config.
       roslaunch launch/description.launch [arm_mode:=fixed] [rviz:=true] -->
  <arg name="params_dir" default="$(dirname)/../params"/>
  <arg name="arm_mode" default="rotating"/>
  <arg name="rviz" default="false"/>
  <arg name="rviz_config" default="$(dirname)/../src/monitor_description/rviz/monitor.rviz"/>
  <arg name="manager" default=""/>  <!-- a nodelet manager to load into; "" = standalone -->
  <arg name="publish_arm_joints" default="true"/>  <!-- false when a simulator or encoder driver does it -->

  <param name="robot_description"
         command="rosrun monitor_common generate_urdf --params $(arg params_dir)/robot.yaml"/>

  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher">
    <param name="publish_frequency" value="100.0"/>
  </node>

  <group if="$(arg publish_arm_joints)">
    <node if="$(eval manager == '')" pkg="nodelet" type="nodelet" name="arm_joint_publisher"
          args="standalone monitor_description/ArmJointPublisherNodelet">
      <rosparam command="load" file="$(arg params_dir)/arm_joint_publisher.yaml"/>
      <param name="motion/mode" value="$(arg arm_mode)"/>
    </node>
    <node unless="$(eval manager == '')" pkg="nodelet" type="nodelet" name="arm_joint_publisher"
          args="load monitor_description/ArmJointPublisherNodelet $(arg manager)">
      <rosparam command="load" file="$(arg params_dir)/arm_joint_publisher.yaml"/>
      <param name="motion/mode" value="$(arg arm_mode)"/>
    </node>
  </group>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_config)"/>
</launch>
