<?xml version="1.0"?>
<package format="2">
  <name>monitor_eval</name>
  <version>0.1.0</version>
  <description>
    Evaluation of MONITOR runs (Python 3, no ROS at run time): ATE and RPE as the TUM RGB-D
    benchmark defines them, tag localization errors (per-axis mean and std, 3D error statistics,
    CDF, boxplot per class, histograms), inventory figures (detected tags, reads, read rate), and a
    Markdown + HTML report of a run folder.
  </description>
  <maintainer email="dev@monitor-robotics.example">MONITOR developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <test_depend>python3-numpy</test_depend>
</package>
