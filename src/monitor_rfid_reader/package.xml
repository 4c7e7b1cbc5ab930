<?xml version="1.0"?>
<package format="2">
  <name>monitor_rfid_reader</name>
  <version>0.1.0</version>
  <description>
    ROS-free driver core for the Impinj R700 UHF-RFID reader through its IoT device interface (REST
    over HTTP(S), NDJSON event stream): preset configuration, event parsing and unit conversion,
    reader-to-host clock mapping, reconnection with backoff; a loopback reader emulator; a reads-CSV
    replay source; the throughput benchmark.
  </description>
  <maintainer email="dev@monitor-robotics.example">MONITOR developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>monitor_common</depend>
  <build_depend>nlohmann-json3-dev</build_depend>
  <depend>libcurl</depend>
  <test_depend>gtest</test_depend>
</package>
