<launch>
  <!-- Replays a reads CSV (t,epc,antenna,frequency_hz,phase_rad,rssi_dbm) on /rfid/reads.
       roslaunch monitor_rfid_reader_ros rfid_replay.launch reads_csv:=/path/reads.csv rate:=1.0 -->
  <arg name="params" default="$(dirname)/../../../params/rfid_replay.yaml"/>
  <arg name="reads_csv"/>
  <arg name="rate" default="1.0"/>
  <arg name="loop" default="false"/>
  <node pkg="nodelet" type="nodelet" name="rfid_replay"
        args="standalone monitor_rfid_reader_ros/RfidReplayNodelet" output="screen">
    <rosparam command="load" file="$(arg params)"/>
    <param name="reads_csv" value="$(arg reads_csv)"/>
    <param name="rate" value="$(arg rate)"/>
    <param name="loop" value="$(arg loop)"/>
  </node>
</launch>
