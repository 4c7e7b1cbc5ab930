cmake_minimum_required(VERSION 3.10)
project(monitor_nav)
find_package(catkin REQUIRED COMPONENTS monitor_common monitor_map monitor_sim)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES monitor_nav
  CATKIN_DEPENDS monitor_common monitor_map
)
add_library(monitor_nav
  src/footprint.cc
  src/safety_layer.cc
  src/costmap.cc
  src/grid_planner.cc
  src/path_follower.cc
  src/route.cc
  src/shelf_distance.cc
)
target_include_directories(monitor_nav PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(monitor_nav PUBLIC ${catkin_LIBRARIES} Eigen3::Eigen yaml-cpp)

install(TARGETS monitor_nav
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
