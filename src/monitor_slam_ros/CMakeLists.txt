cmake_minimum_required(VERSION 3.10)
project(monitor_slam_ros)
find_package(catkin REQUIRED COMPONENTS monitor_common monitor_map monitor_slam monitor_map_ros
  monitor_ros_common monitor_msgs monitor_sarfid_ros roscpp nodelet pluginlib nav_msgs sensor_msgs geometry_msgs std_srvs tf2
  tf2_ros message_filters cv_bridge)
catkin_package(CATKIN_DEPENDS monitor_slam monitor_map_ros roscpp nodelet)
include_directories(include ${catkin_INCLUDE_DIRS})

monitor_add_nodelet_library(monitor_slam_ros_nodelets src/slam_nodelet.cc)

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  monitor_add_gtest(monitor_slam_ros_test test/params_files_test.cc)
  target_link_libraries(monitor_slam_ros_test ${catkin_LIBRARIES})
  target_compile_definitions(monitor_slam_ros_test PRIVATE
    MONITOR_PARAMS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../params")
  add_rostest_gtest(slam_mapping_rostest test/sim_mapping_session.test
    test/sim_mapping_session_rostest.cc)
  target_link_libraries(slam_mapping_rostest ${catkin_LIBRARIES})
  add_rostest_gtest(slam_services_rostest test/sim_slam_services.test
    test/sim_slam_services_rostest.cc)
  target_link_libraries(slam_services_rostest ${catkin_LIBRARIES})
  add_rostest_gtest(slam_no_database_rostest test/slam_no_database.test
    test/slam_no_database_rostest.cc)
  target_link_libraries(slam_no_database_rostest ${catkin_LIBRARIES})
endif()
