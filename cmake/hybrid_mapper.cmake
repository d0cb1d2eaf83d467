# Hybrid mapper (issues 11 + 12, DESIGN.md section 9, thesis 5.5.6, 6.5.2): the ROS-free layer
# `aos_hybrid_mapper` that owns a RoomMapper per visited room plus the TopologicalMap, routes
# data to the current room, switches rooms and fills the hybrid map's RoomSnapshot; and its
# gtests. Included by the top-level CMakeLists.txt after the hybrid_map include.
if(TARGET aos_mapping AND TARGET aos_hybrid_map)
  file(GLOB AOS_HYBRID_MAPPER_SOURCES CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/src/hybrid_mapper/*.cpp)
  list(FILTER AOS_HYBRID_MAPPER_SOURCES EXCLUDE REGEX "_main\\.cpp$")
  add_library(aos_hybrid_mapper ${AOS_HYBRID_MAPPER_SOURCES})
  target_include_directories(aos_hybrid_mapper PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_compile_options(aos_hybrid_mapper PRIVATE -O2)
  target_link_libraries(aos_hybrid_mapper aos_mapping aos_hybrid_map)

  if(CATKIN_ENABLE_TESTING)
    file(GLOB AOS_HYBRID_MAPPER_TESTS CONFIGURE_DEPENDS
      ${CMAKE_CURRENT_SOURCE_DIR}/test/cpp/hybrid_mapper/test_*.cpp)
    catkin_add_gtest(test_hybrid_mapper ${AOS_HYBRID_MAPPER_TESTS} test/cpp/slam/test_main.cpp)
    if(TARGET test_hybrid_mapper)
      target_link_libraries(test_hybrid_mapper aos_hybrid_mapper)
      target_compile_definitions(test_hybrid_mapper PRIVATE
        AOS_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    endif()
  endif()
else()
  message(WARNING "aos_mapping or aos_hybrid_map missing: aos_hybrid_mapper is not built")
endif()
