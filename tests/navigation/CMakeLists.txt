# Synthetic depth frames of furnished rooms: the OctoMap agreement test and bench/nav_bench.cpp.
add_library(hestia_depth_room STATIC depth_room.cpp)
target_include_directories(hestia_depth_room PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hestia_depth_room PUBLIC hestia::navigation PRIVATE hestia_warnings)

# Unit tests of hestia::navigation: maps, planning, rendering.
add_executable(navigation_tests map_test.cpp planner_test.cpp render_test.cpp rooms_test.cpp octomap_test.cpp
               octomap_pcl_test.cpp octomap_agreement_test.cpp)
target_link_libraries(navigation_tests PRIVATE hestia::navigation hestia_depth_room GTest::gtest GTest::gtest_main
                      hestia_warnings)
target_compile_definitions(navigation_tests PRIVATE HESTIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(navigation_tests TEST_PREFIX "nav." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
# PCL headers for octomap_pcl_test.cpp only (pkg-config, as navigation/ does).
pkg_check_modules(PCL_IO_TEST REQUIRED pcl_io)
target_include_directories(navigation_tests SYSTEM PRIVATE ${PCL_IO_TEST_INCLUDE_DIRS})
