<launch>
  <!-- A simulated inventory round with the live stack, on sim time:
         simulator (monitor_sim_ros) -> robot model (URDF + robot_state_publisher; the simulator
         publishes the arm joint states) -> one nodelet manager with the odometry fusion (RGB-D +
         T265 + wheels: /odom, tf odom -> base_link), the map server, AMCL (map -> odom) and SARFID
         (/rfid/reads + tf -> /sarfid/tags, /sarfid/markers, the inventory file on exit).
       The offline main job (make demo) runs the same cores through the offline tools.
       roslaunch launch/sim_inventory_round.launch [scenario:=C] [antennas:=rotating|fixed]
                 [rounds:=1] [seed:=1] [rviz:=true] [bag:=/path/run.bag]
                 [inventory_file:=/path/tags.csv] -->
  <arg name="scenario" default="C"/>          <!-- A | B | C | tiny -->
  <arg name="antennas" default="rotating"/>
  <arg name="rounds" default="0"/>            <!-- 0: the scenario's -->
  <arg name="seed" default="1"/>
  <arg name="real_time_factor" default="3.0"/>
  <arg name="rviz" default="false"/>
  <arg name="bag" default=""/>                <!-- record every topic to this bag -->
  <arg name="inventory_file" default=""/>     <!-- SARFID writes the T.csv inventory here on exit -->
  <arg name="initial_pose_x" default="2.0"/>  <!-- the dock: the route's first waypoint -->
  <arg name="initial_pose_y" default="4.0"/>
  <arg name="initial_pose_a" default="0.0"/>
  <arg name="params_dir" default="$(dirname)/../params"/>
  <arg name="scenario_file" default="$(arg params_dir)/scenarios/shop_$(arg scenario).yaml"
       unless="$(eval scenario == 'tiny')"/>
  <arg name="scenario_file" default="$(arg params_dir)/scenarios/tiny.yaml"
       if="$(eval scenario == 'tiny')"/>
  <arg name="map_file" default="$(dirname)/../maps/shop_$(arg scenario).yaml"/>

  <param name="/use_sim_time" value="true"/>
  <include file="$(find monitor_sim_ros)/launch/simulator.launch">
    <arg name="scenario" value="$(arg scenario_file)"/>
    <arg name="antennas" value="$(arg antennas)"/>
    <arg name="rounds" value="$(arg rounds)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
  </include>

  <include file="$(dirname)/description.launch">
    <arg name="params_dir" value="$(arg params_dir)"/>
    <arg name="publish_arm_joints" value="false"/>
    <arg name="rviz" value="$(arg rviz)"/>
  </include>

  <node pkg="nodelet" type="nodelet" name="monitor_manager" args="manager" output="screen"/>
  <node pkg="nodelet" type="nodelet" name="odometry_fusion"
        args="load monitor_vo_ros/OdometryFusionNodelet monitor_manager">
    <rosparam command="load" file="$(arg params_dir)/odometry_fusion.yaml"/>
    <rosparam command="load" ns="odometry" file="$(arg params_dir)/rgbd_odometry.yaml"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="map_server"
        args="load monitor_map_ros/MapServerNodelet monitor_manager">
    <param name="map_file" value="$(arg map_file)"/>
    <param name="frame_id" value="map"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="amcl" args="load monitor_amcl_ros/AmclNodelet monitor_manager">
    <rosparam command="load" file="$(arg params_dir)/amcl.yaml"/>
    <param name="initial_pose_x" value="$(arg initial_pose_x)"/>
    <param name="initial_pose_y" value="$(arg initial_pose_y)"/>
    <param name="initial_pose_a" value="$(arg initial_pose_a)"/>
    <param name="use_saved_pose" value="false"/>
  </node>

  <node pkg="nodelet" type="nodelet" name="sarfid"
        args="load monitor_sarfid_ros/SarfidNodelet monitor_manager">
    <rosparam command="load" file="$(arg params_dir)/sarfid_nodelet.yaml"/>
    <param name="inventory_file" value="$(arg inventory_file)"/>
  </node>

  <node if="$(eval bag != '')" pkg="rosbag" type="record" name="record" args="-a -O $(arg bag)"/>
</launch>
