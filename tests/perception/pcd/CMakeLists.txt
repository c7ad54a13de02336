# The shared PCD header check (perception/pcd), and that both readers of PCD
# files (perception's load_pcd, navigation's read_pcd) report through it.
add_executable(pcd_header_tests pcd_header_test.cpp)
target_link_libraries(pcd_header_tests PRIVATE hestia::perception::pcd hestia::perception::scene hestia::navigation
  GTest::gtest GTest::gtest_main hestia_warnings)
target_compile_definitions(pcd_header_tests PRIVATE HESTIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(pcd_header_tests TEST_PREFIX "perception.pcd." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
