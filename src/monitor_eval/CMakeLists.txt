cmake_minimum_required(VERSION 3.10)
project(monitor_eval)

find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

catkin_install_python(PROGRAMS scripts/monitor_eval
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # Python unittest modules test/test_*.py, run by test/run_unittests.py, which writes JUnit XML
  # where catkin_test_results looks and exits non-zero on a failure. Debian's python3 (numpy,
  # matplotlib) is used, not pyenv's.
  set(MONITOR_EVAL_PYTHON /usr/bin/python3 CACHE FILEPATH "Python 3 with numpy and matplotlib")
  set(_xml ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/unittest-monitor_eval.xml)
  catkin_run_tests_target(unittest monitor_eval unittest-monitor_eval.xml
    COMMAND "PYENV_VERSION=system MPLBACKEND=Agg ${MONITOR_EVAL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test/run_unittests.py --xml ${_xml}"
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
endif()
