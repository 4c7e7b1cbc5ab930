<library path="lib/libmonitor_sarfid_ros_nodelets">
  <class name="monitor_sarfid_ros/SarfidNodelet" type="monitor_sarfid_ros::SarfidNodelet"
         base_class_type="nodelet::Nodelet">
    <description>SARFID 3D tag localization from /rfid/reads and the antenna poses on tf.</description>
  </class>
</library>
