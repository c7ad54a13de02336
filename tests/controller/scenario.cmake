# The controller loop (issue #5): in-process tests of the base, localization
# and the loop on the real engine, and end-to-end tests of `hestia run` and
# `hestia demo`: golden timelines (tests/data/scripts/*.golden; regenerate
# with HESTIA_UPDATE_GOLDENS=1 ctest --test-dir build -R scenario.golden),
# the bad-script corpus, exit codes and --json. Included from
# tests/controller/CMakeLists.txt.
add_executable(controller_tests ${CMAKE_CURRENT_LIST_DIR}/controller_test.cpp)
target_link_libraries(controller_tests PRIVATE hestia::controller GTest::gtest GTest::gtest_main
  nlohmann_json::nlohmann_json hestia_warnings)
gtest_discover_tests(controller_tests TEST_PREFIX "controller." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

add_executable(scenario_tests ${CMAKE_CURRENT_LIST_DIR}/scenario_test.cpp)
target_link_libraries(scenario_tests PRIVATE GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json
  hestia_warnings)
target_compile_definitions(scenario_tests PRIVATE
  HESTIA_BIN="$<TARGET_FILE:hestia>"
  HESTIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(scenario_tests hestia)
gtest_discover_tests(scenario_tests TEST_PREFIX "scenario." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
