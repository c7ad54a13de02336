# End-to-end tests of `hestia console`: scripts, pipes, a pseudo-terminal
# (forkpty, libutil) and the hostile-input catalogue in tests/data/console.
add_executable(console_e2e_tests console_e2e_test.cpp)
# hestia::kb: to write an observed hazard into the state file, as perception does.
target_link_libraries(console_e2e_tests PRIVATE GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json
  util hestia::kb hestia_warnings)
target_compile_definitions(console_e2e_tests PRIVATE
  HESTIA_BIN="$<TARGET_FILE:hestia>"
  HESTIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(console_e2e_tests hestia)
gtest_discover_tests(console_e2e_tests TEST_PREFIX "console." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
