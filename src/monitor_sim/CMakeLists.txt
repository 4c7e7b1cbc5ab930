cmake_minimum_required(VERSION 3.10)
project(monitor_sim)

find_package(catkin REQUIRED COMPONENTS monitor_common)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES monitor_sim
  CATKIN_DEPENDS monitor_common
  DEPENDS EIGEN3 YAML_CPP
)

add_library(monitor_sim
  src/scenario.cc
  src/world.cc
  src/motion.cc
  src/rf_model.cc
  src/sensors.cc
  src/simulator.cc
)
target_include_directories(monitor_sim PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(monitor_sim PUBLIC ${catkin_LIBRARIES} Eigen3::Eigen yaml-cpp)

add_executable(sim_export src/sim_export_main.cc)
target_link_libraries(sim_export monitor_sim)

install(TARGETS monitor_sim sim_export
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  monitor_add_gtest(monitor_sim_test
    test/scenario_test.cc
    test/rf_model_test.cc
    test/world_test.cc
    test/motion_sensors_test.cc
    test/params_files_test.cc
  )
  target_link_libraries(monitor_sim_test monitor_sim)
  target_compile_definitions(monitor_sim_test PRIVATE
    MONITOR_PARAMS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../params")
endif()
