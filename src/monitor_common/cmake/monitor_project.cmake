# Project-wide build settings of the MONITOR stack, included by every package through
# find_package(catkin COMPONENTS monitor_common) (CFG_EXTRAS) or directly by monitor_common.
if(NOT CMAKE_CXX_STANDARD)
  set(CMAKE_CXX_STANDARD 17)
endif()
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options(-Wall -Wextra -Wno-unused-parameter)
endif()

# monitor_add_gtest(<target> <sources>...): a core unit test (gtest with its main), registered with
# catkin so that catkin_test_results sees it.
function(monitor_add_gtest target)
  catkin_add_gtest(${target} ${ARGN})
  if(TARGET ${target})
    target_link_libraries(${target} gtest_main)
  endif()
endfunction()
