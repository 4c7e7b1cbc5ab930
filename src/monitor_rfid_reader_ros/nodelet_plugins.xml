<library path="lib/libmonitor_rfid_reader_nodelets">
  <class name="monitor_rfid_reader_ros/RfidReaderNodelet"
         type="monitor_rfid_reader_ros::RfidReaderNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Impinj R700 (IoT device interface) driver: publishes rfid/reads.</description>
  </class>
  <class name="monitor_rfid_reader_ros/RfidReplayNodelet"
         type="monitor_rfid_reader_ros::RfidReplayNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Replays a reads CSV on rfid/reads.</description>
  </class>
</library>
