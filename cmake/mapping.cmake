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
  src/mapping/room_type_map.cpp
  src/mapping/doorway_mapper.cpp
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
    test/cpp/mapping/test_room_type_map.cpp
    test/cpp/mapping/test_doorway_mapper.cpp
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
