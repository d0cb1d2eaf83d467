# SLAM (issue 5, DESIGN.md section 9): the ROS-free RBPF core `aos_slam`, the offline runner
# used by scripts/slam_benchmark, the roscpp node `slam_node`, and the gtests.
# Included by the top-level CMakeLists.txt after catkin_package().
find_package(ZLIB)  # optional: lets the CARMEN reader open .gz logs directly

add_library(aos_slam
  src/slam/tiled_grid.cpp
  src/slam/motion_model.cpp
  src/slam/scan_matcher.cpp
  src/slam/resampling.cpp
  src/slam/rbpf_slam.cpp
  src/slam/slam_options.cpp
  src/slam/occupancy_map.cpp
  src/slam/carmen_log.cpp)
target_include_directories(aos_slam PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(aos_slam PRIVATE -O2)
if(ZLIB_FOUND)
  target_compile_definitions(aos_slam PRIVATE AOS_SLAM_HAVE_ZLIB)
  target_link_libraries(aos_slam ${ZLIB_LIBRARIES})
  target_include_directories(aos_slam PRIVATE ${ZLIB_INCLUDE_DIRS})
endif()

add_executable(slam_offline src/slam/slam_offline_main.cpp)
target_link_libraries(slam_offline aos_slam)

add_executable(slam_node
  src/slam/slam_node_main.cpp
  src/slam/slam_node.cpp
  src/slam/ros_conversion.cpp)
target_link_libraries(slam_node aos_slam ${catkin_LIBRARIES})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_slam_core
    test/cpp/slam/test_motion_model.cpp
    test/cpp/slam/test_tiled_grid.cpp
    test/cpp/slam/test_scan_matcher.cpp
    test/cpp/slam/test_rbpf_slam.cpp
    test/cpp/slam/test_carmen_log.cpp
    test/cpp/slam/test_gmapping_equivalence.cpp
    test/cpp/slam/test_main.cpp)
  if(TARGET test_slam_core)
    target_link_libraries(test_slam_core aos_slam)
    target_compile_definitions(test_slam_core PRIVATE
      AOS_SLAM_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/bags")
  endif()
  catkin_add_gtest(test_slam_ros_conversion
    test/cpp/slam/test_ros_conversion.cpp
    src/slam/ros_conversion.cpp
    test/cpp/slam/test_main.cpp)
  if(TARGET test_slam_ros_conversion)
    target_include_directories(test_slam_ros_conversion PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/slam)
    target_link_libraries(test_slam_ros_conversion aos_slam ${catkin_LIBRARIES})
  endif()
endif()
