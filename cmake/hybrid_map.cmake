# Hybrid map (issue 12, DESIGN.md section 9): the ROS-free topological-map layer
# `aos_hybrid_map` above the per-room semantic maps (topology, room switch,
# Object-Probability-Map, room attributes, save/restore), its ROS message conversions, a
# benchmark and the gtests. Included by the top-level CMakeLists.txt after catkin_package().
file(GLOB AOS_HYBRID_MAP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/hybrid_map/*.cpp)
list(FILTER AOS_HYBRID_MAP_SOURCES EXCLUDE REGEX "(ros_conversion|_main)\\.cpp$")

add_library(aos_hybrid_map ${AOS_HYBRID_MAP_SOURCES})
target_include_directories(aos_hybrid_map PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(aos_hybrid_map PRIVATE -O2)

# Attribute computation on a home-sized room (docs/hybrid_map.md gives the figures).
add_executable(hybrid_map_benchmark src/hybrid_map/hybrid_map_benchmark_main.cpp)
target_link_libraries(hybrid_map_benchmark aos_hybrid_map)
target_compile_definitions(hybrid_map_benchmark PRIVATE
  AOS_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

if(CATKIN_ENABLE_TESTING)
  file(GLOB AOS_HYBRID_MAP_TESTS CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/test/cpp/hybrid_map/test_*.cpp)
  list(FILTER AOS_HYBRID_MAP_TESTS EXCLUDE REGEX "test_ros_conversion\\.cpp$")
  catkin_add_gtest(test_hybrid_map_core ${AOS_HYBRID_MAP_TESTS}
    test/cpp/slam/test_main.cpp)
  if(TARGET test_hybrid_map_core)
    target_link_libraries(test_hybrid_map_core aos_hybrid_map)
    target_compile_definitions(test_hybrid_map_core PRIVATE
      AOS_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/hybrid_map/ros_conversion.cpp)
    catkin_add_gtest(test_hybrid_map_ros_conversion
      test/cpp/hybrid_map/test_ros_conversion.cpp
      src/hybrid_map/ros_conversion.cpp
      test/cpp/slam/test_main.cpp)
    if(TARGET test_hybrid_map_ros_conversion)
      target_include_directories(test_hybrid_map_ros_conversion PRIVATE
        ${CMAKE_CURRENT_SOURCE_DIR}/src/hybrid_map)
      add_dependencies(test_hybrid_map_ros_conversion ${PROJECT_NAME}_generate_messages_cpp)
      target_link_libraries(test_hybrid_map_ros_conversion aos_hybrid_map ${catkin_LIBRARIES})
      target_compile_definitions(test_hybrid_map_ros_conversion PRIVATE
        AOS_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    endif()
  endif()
endif()
