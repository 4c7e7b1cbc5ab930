<library path="lib/libmonitor_map_ros_nodelets">
  <class name="monitor_map_ros/MapServerNodelet" type="monitor_map_ros::MapServerNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Loads a map_server YAML + image; publishes /map (latched), /map_metadata and serves static_map.</description>
  </class>
  <class name="monitor_map_ros/MapSaverNodelet" type="monitor_map_ros::MapSaverNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Writes the maps received on /map as map_server YAML + image.</description>
  </class>
</library>
