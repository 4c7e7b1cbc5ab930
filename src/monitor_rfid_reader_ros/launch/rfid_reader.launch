<launch>
  <!-- The R700 driver: publishes /rfid/reads (monitor_msgs/RfidReadArray) and /diagnostics.
       roslaunch monitor_rfid_reader_ros rfid_reader.launch base_url:=https://192.168.1.100 -->
  <arg name="params" default="$(dirname)/../../../params/rfid_reader.yaml"/>
  <arg name="base_url" default="https://192.168.1.100"/>
  <node pkg="nodelet" type="nodelet" name="rfid_reader"
        args="standalone monitor_rfid_reader_ros/RfidReaderNodelet" output="screen">
    <rosparam command="load" file="$(arg params)"/>
    <param name="base_url" value="$(arg base_url)"/>
  </node>
</launch>
