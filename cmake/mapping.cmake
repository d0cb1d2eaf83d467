# Semantic room maps (issue 11, DESIGN.md section 9, thesis 5.5.1-5.5.4, 6.5): the ROS-free
# core `aos_mapping` (OctoMap, navigation map, object maps, room-type maps, doorways, the
# per-particle RoomMapper on top of aos_slam), its benchmark, the offline runner and the
# roscpp node `mapping_node`, and the gtests. Included by the top-level CMakeLists.txt after
# catkin_package().
add_library(aos_mapping
  src/mapping/mapping_options.cpp
  src/mapping/cloud_preparation.cpp
  src/mapping/octo_mapper.cpp
  src/mapping/navigation_map.cpp
  src/mapping/object_map.cpp
  src/mapping/detection_ranges.cpp
  src/mapping/room_type_map.cpp
  src/mapping/doorway_mapper.cpp
  src/mapping/odometry_guard.cpp
  src/mapping/room_mapper.cpp
  src/mapping/map_export.cpp)
target_include_directories(aos_mapping PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${OCTOMAP_INCLUDE_DIRS})
target_compile_options(aos_mapping PRIVATE -O2)
target_link_libraries(aos_mapping aos_slam ${OCTOMAP_LIBRARIES})

add_executable(mapping_benchmark_core src/mapping/mapping_benchmark_main.cpp)
target_link_libraries(mapping_benchmark_core aos_mapping)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_mapping_core
    test/cpp/mapping/test_object_map.cpp
    test/cpp/mapping/test_detection_ranges.cpp
    test/cpp/mapping/test_room_type_map.cpp
    test/cpp/mapping/test_doorway_mapper.cpp
    test/cpp/mapping/test_odometry_guard.cpp
    test/cpp/mapping/test_octo_mapper.cpp
    test/cpp/mapping/test_room_mapper.cpp
    test/cpp/mapping/test_map_export.cpp
    test/cpp/slam/test_main.cpp)
  if(TARGET test_mapping_core)
    target_compile_definitions(test_mapping_core PRIVATE
      AOS_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    target_link_libraries(test_mapping_core aos_mapping)
  endif()
endif()

# ---- ROS side: the pipeline shared by the node and the offline runner ----------------------
# librosbag straight from its library (its CMake config pulls in packages that are not
# there): the C++ API is header + librosbag / librosbag_storage
find_library(AOS_ROSBAG_LIBRARY rosbag)
find_library(AOS_ROSBAG_STORAGE_LIBRARY rosbag_storage)
find_path(AOS_ROSBAG_INCLUDE_DIR rosbag/bag.h)
# Debian's rosbag/bag.h includes pluginlib/class_loader.hpp, which Debian ships in the
# ROS 2 layout (/usr/include/<pkg>/<pkg>/...) together with the headers it needs
set(AOS_ROSBAG_EXTRA_INCLUDES)
foreach(pkg pluginlib class_loader rcpputils ament_index_cpp rcutils)
  if(IS_DIRECTORY /usr/include/${pkg}/${pkg})
    list(APPEND AOS_ROSBAG_EXTRA_INCLUDES /usr/include/${pkg})
  endif()
endforeach()
# the pipeline drives the hybrid mapper (cmake/hybrid_mapper.cmake, included later: the
# target is resolved at generation time) and answers with the hybrid map's ros_conversion
add_library(aos_mapping_ros
  src/mapping/mapping_pipeline.cpp
  src/mapping/hybrid_report.cpp
  src/slam/ros_conversion.cpp
  src/hybrid_map/ros_conversion.cpp)
target_include_directories(aos_mapping_ros PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src/slam
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mapping ${CMAKE_CURRENT_SOURCE_DIR}/src
  ${CATKIN_DEVEL_PREFIX}/include)
target_link_libraries(aos_mapping_ros aos_mapping aos_hybrid_mapper ${catkin_LIBRARIES})
add_dependencies(aos_mapping_ros ${PROJECT_NAME}_generate_messages_cpp)

add_executable(mapping_node
  src/mapping/mapping_node_main.cpp
  src/mapping/mapping_node.cpp)
target_link_libraries(mapping_node aos_mapping_ros ${catkin_LIBRARIES})
target_compile_definitions(mapping_node PRIVATE AOS_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

if(AOS_ROSBAG_LIBRARY AND AOS_ROSBAG_STORAGE_LIBRARY AND AOS_ROSBAG_INCLUDE_DIR)
  add_executable(mapping_offline src/mapping/mapping_offline_main.cpp)
  target_include_directories(mapping_offline PRIVATE ${AOS_ROSBAG_INCLUDE_DIR}
    ${AOS_ROSBAG_EXTRA_INCLUDES})
  target_link_libraries(mapping_offline aos_mapping_ros ${AOS_ROSBAG_LIBRARY}
    ${AOS_ROSBAG_STORAGE_LIBRARY} ${catkin_LIBRARIES})
  target_compile_definitions(mapping_offline PRIVATE AOS_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
else()
  message(WARNING "rosbag (librosbag-dev) not found: mapping_offline is not built")
endif()

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_mapping_pipeline
    test/cpp/mapping/test_mapping_pipeline.cpp
    test/cpp/mapping/test_mapping_pipeline_tf.cpp
    test/cpp/mapping/test_hybrid_report.cpp
    test/cpp/slam/test_main.cpp)
  if(TARGET test_mapping_pipeline)
    target_compile_definitions(test_mapping_pipeline PRIVATE
      AOS_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    target_link_libraries(test_mapping_pipeline aos_mapping_ros ${catkin_LIBRARIES})
  endif()
endif()
