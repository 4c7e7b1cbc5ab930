<library path="lib/libmonitor_nav_nodelets">
  <class name="monitor_nav_ros/SafetyLayerNodelet" type="monitor_nav_ros::SafetyLayerNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Safety layer between cmd_vel_in and cmd_vel: slows and stops from /scan, stops on
      a stale scan, lost localization or a non-finite command; reports why.</description>
  </class>
  <class name="monitor_nav_ros/NavigationNodelet" type="monitor_nav_ros::NavigationNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Goals on /map (A*, pure pursuit, recovery) and the inventory route follower;
      publishes cmd_vel_in for the safety layer, the plan and the status.</description>
  </class>
</library>
