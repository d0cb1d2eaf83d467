cmake_minimum_required(VERSION 3.10)
project(active_object_search)

# Optimised by default: OctoMap and scan matching run ~12x slower in Debug
# (octomap_mapping #71).
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

set(AOS_CATKIN_COMPONENTS
  roscpp rospy std_msgs geometry_msgs sensor_msgs nav_msgs actionlib actionlib_msgs
  move_base_msgs tf2 tf2_ros tf2_msgs rosgraph_msgs diagnostic_msgs message_filters
  message_generation)
find_package(catkin REQUIRED COMPONENTS ${AOS_CATKIN_COMPONENTS})
find_package(octomap REQUIRED)

catkin_python_setup()

# ---- interfaces (DESIGN.md section 4) -----------------------------------------------
# (CONFIGURE_DEPENDS: a new file re-runs CMake at the next build, no --force-cmake)
file(GLOB AOS_MSG_FILES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/msg msg/*.msg)
file(GLOB AOS_SRV_FILES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/srv srv/*.srv)
file(GLOB AOS_ACTION_FILES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/action action/*.action)
add_message_files(FILES ${AOS_MSG_FILES})
add_service_files(FILES ${AOS_SRV_FILES})
add_action_files(FILES ${AOS_ACTION_FILES})
generate_messages(DEPENDENCIES std_msgs geometry_msgs sensor_msgs nav_msgs actionlib_msgs)

catkin_package(
  INCLUDE_DIRS include
  CATKIN_DEPENDS roscpp rospy std_msgs geometry_msgs sensor_msgs nav_msgs actionlib
                 actionlib_msgs move_base_msgs tf2 tf2_ros tf2_msgs diagnostic_msgs message_runtime
  DEPENDS OCTOMAP
)

include_directories(include ${catkin_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS})

# ---- C++ components: each layer brings its own cmake/<layer>.cmake ---------------------
# (targets, node executables and gtests; sources under src/<layer>/, tests under
# test/cpp/<layer>/)
include(cmake/slam.cmake OPTIONAL)
include(cmake/mapping.cmake OPTIONAL)
include(cmake/hybrid_map.cmake OPTIONAL)
include(cmake/hybrid_mapper.cmake OPTIONAL)

# ---- Python executables ---------------------------------------------------------------
# Installed with install(PROGRAMS) rather than catkin_install_python(): the latter puts
# relay scripts into devel/ whose shebang is PYTHON_EXECUTABLE (/usr/bin/python3, which
# lacks the pip packages), and rosrun/roslaunch would prefer them. Without a relay they
# find scripts/<node> in the package, whose `#!/usr/bin/env python3` resolves to the venv
# that scripts/ros_env puts first on PATH.
# files only: a scripts/__pycache__ (a tool that imports a script) is no program
file(GLOB AOS_SCRIPTS LIST_DIRECTORIES false CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scripts/*)
install(PROGRAMS ${AOS_SCRIPTS} DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(DIRECTORY launch config data msg srv action
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# ---- tests ----------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)
  # every launch file resolves: args, includes, node executables
  roslaunch_add_file_check(launch)
  # C++ can include and (de)serialise every generated type
  catkin_add_gtest(test_interfaces test/cpp/test_interfaces.cpp)
  if(TARGET test_interfaces)
    add_dependencies(test_interfaces ${PROJECT_NAME}_generate_messages_cpp)
    target_link_libraries(test_interfaces ${catkin_LIBRARIES})
  endif()
  file(GLOB AOS_ROSTESTS CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} test/rostest/*.test)
  foreach(t ${AOS_ROSTESTS})
    add_rostest(${t})
  endforeach()
endif()
