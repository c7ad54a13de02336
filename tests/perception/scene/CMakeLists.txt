# Tests of perception/scene (issue #7): synthetic scenes with known ground
# truth (generated here, synthetic_scene.cpp) and the PCL sample clouds in
# ../shared/data/pcl.
add_library(hestia_synthetic_scene STATIC synthetic_scene.cpp)
target_include_directories(hestia_synthetic_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hestia_synthetic_scene PUBLIC hestia::perception::scene PRIVATE hestia_warnings)

# The real clouds of ../shared/data with their poses, and the zone
# comparisons (fast against baseline, zones against labels): tests and bench.
add_library(hestia_real_scenes STATIC real_scenes.cpp)
target_include_directories(hestia_real_scenes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hestia_real_scenes PUBLIC hestia::perception::scene PRIVATE hestia_warnings)

add_executable(perception_scene_tests ogt_test.cpp zones_test.cpp doors_test.cpp superficial_test.cpp
  object_map_test.cpp real_clouds_test.cpp mosd_test.cpp detections_io_test.cpp)
target_link_libraries(perception_scene_tests PRIVATE hestia_synthetic_scene hestia_real_scenes hestia::perception::scene
  GTest::gtest GTest::gtest_main hestia_warnings)
target_compile_definitions(perception_scene_tests PRIVATE HESTIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(perception_scene_tests TEST_PREFIX "perception." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# End-to-end: `hestia perceive` and `hestia hazards` on the real binary.
add_executable(perceive_e2e_tests perceive_e2e_test.cpp)
target_include_directories(perceive_e2e_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/controller)
target_link_libraries(perceive_e2e_tests PRIVATE hestia_synthetic_scene GTest::gtest GTest::gtest_main
  nlohmann_json::nlohmann_json hestia_warnings)
target_compile_definitions(perceive_e2e_tests PRIVATE HESTIA_BIN="$<TARGET_FILE:hestia>")
add_dependencies(perceive_e2e_tests hestia)
gtest_discover_tests(perceive_e2e_tests TEST_PREFIX "perception.cli." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
