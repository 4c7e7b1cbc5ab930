<launch>
  <!-- RGB-D odometry fused with the T265 and the wheels: /odom and tf odom -> base_link. -->
  <arg name="manager" default=""/>
  <node pkg="nodelet" type="nodelet" name="odometry_fusion"
        args="$(eval ('standalone' if manager == '' else 'load') + ' monitor_vo_ros/OdometryFusionNodelet ' + manager)">
    <rosparam command="load" file="$(dirname)/../../../params/odometry_fusion.yaml"/>
    <rosparam command="load" ns="odometry" file="$(dirname)/../../../params/rgbd_odometry.yaml"/>
  </node>
</launch>
