<library path="lib/libmonitor_amcl_ros_nodelets">
  <class name="monitor_amcl_ros/AmclNodelet" type="monitor_amcl_ros::AmclNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Adaptive Monte Carlo localization on /map from /scan and the odom -> base tf.</description>
  </class>
</library>
