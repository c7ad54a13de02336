# End-to-end tests of `hestia plan` and `hestia map` on the real binary
# (examples/aws_small_house and synthetic maps). Included from
# tests/controller/CMakeLists.txt.
add_executable(nav_e2e_tests ${CMAKE_CURRENT_LIST_DIR}/nav_e2e_test.cpp ${CMAKE_CURRENT_LIST_DIR}/nav_rooms_e2e_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/nav_octomap_e2e_test.cpp)
target_link_libraries(nav_e2e_tests PRIVATE GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json
  hestia::navigation hestia_warnings)
target_compile_definitions(nav_e2e_tests PRIVATE
  HESTIA_BIN="$<TARGET_FILE:hestia>"
  HESTIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(nav_e2e_tests hestia)
gtest_discover_tests(nav_e2e_tests TEST_PREFIX "cli.nav." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
