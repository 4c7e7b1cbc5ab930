<library path="lib/libmonitor_vo_nodelets">
  <class name="monitor_vo_ros/OdometryFusionNodelet"
         type="monitor_vo_ros::OdometryFusionNodelet"
         base_class_type="nodelet::Nodelet">
    <description>RGB-D feature odometry fused with the T265 and the wheels: /odom and tf odom -> base_link.</description>
  </class>
</library>
