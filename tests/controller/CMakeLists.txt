# End-to-end tests of the real `hestia` binary: exit codes, text, --json.
find_package(SQLite3 REQUIRED)  # state_house_e2e_test.cpp builds an old state file by SQL
add_executable(cli_e2e_tests cli_e2e_test.cpp house_test_e2e_test.cpp state_house_e2e_test.cpp
  json_vocabulary_e2e_test.cpp)
# hestia::kb: to write an observed hazard into a state file as perception would.
target_link_libraries(cli_e2e_tests PRIVATE GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json SQLite::SQLite3
  hestia::kb hestia_warnings)
target_compile_definitions(cli_e2e_tests PRIVATE
  HESTIA_BIN="$<TARGET_FILE:hestia>"
  HESTIA_RULES_STATE_FILE="${HESTIA_RULES_STATE_FILE}"
  HESTIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(cli_e2e_tests hestia)
gtest_discover_tests(cli_e2e_tests TEST_PREFIX "cli." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
# The display width tables pad by: the one source file, no binary needed.
add_executable(text_width_tests text_width_test.cpp ${PROJECT_SOURCE_DIR}/controller/app/shared/text_width.cpp)
target_include_directories(text_width_tests PRIVATE ${PROJECT_SOURCE_DIR}/controller/app/shared)
target_link_libraries(text_width_tests PRIVATE GTest::gtest GTest::gtest_main hestia_warnings)
gtest_discover_tests(text_width_tests TEST_PREFIX "app." DISCOVERY_TIMEOUT 60)
include(${CMAKE_CURRENT_SOURCE_DIR}/corpus.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/nav.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/console.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/scenario.cmake)

# The one error mapping of the application (controller/app/shared/errors.hpp),
# in process, on the real engine.
add_executable(app_errors_tests errors_test.cpp)
target_link_libraries(app_errors_tests PRIVATE hestia_app GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json
  hestia_warnings)
gtest_discover_tests(app_errors_tests TEST_PREFIX "app." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
# `hestia serve` end to end (issue #15): the real server on a free port,
# talked to over HTTP with cpp-httplib's client.
pkg_check_modules(CPPHTTPLIB_TEST REQUIRED IMPORTED_TARGET cpp-httplib)
# serve_events_e2e: its live event stream (GET /api/v1/events) and CLI
# changes reaching it. hestia::kb: to enrol a person in a state file
# before the server opens it. serve_loop_e2e: the controller loop (--sim,
# --speed) seen through the stream and GET /state.
foreach(name serve_e2e serve_events_e2e serve_ops_e2e serve_loop_e2e)
  add_executable(${name}_tests ${name}_test.cpp)
  target_link_libraries(${name}_tests PRIVATE GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json
    PkgConfig::CPPHTTPLIB_TEST hestia::kb hestia_warnings)
  target_compile_definitions(${name}_tests PRIVATE HESTIA_BIN="$<TARGET_FILE:hestia>"
    HESTIA_FACTS_DIR="${PROJECT_SOURCE_DIR}/facts" HESTIA_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/examples/scripts")
  add_dependencies(${name}_tests hestia)
  gtest_discover_tests(${name}_tests TEST_PREFIX "serve." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
endforeach()
# Hostile requests, CORS, HTTPS and SIGKILL against the real server
# (serve_hostile_e2e_test.cpp); sqlite reads the state file beside it, and
# the openssl binary makes a throwaway certificate.
find_package(SQLite3 REQUIRED)
add_executable(serve_hostile_e2e_tests serve_hostile_e2e_test.cpp)
target_link_libraries(serve_hostile_e2e_tests PRIVATE GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json
  PkgConfig::CPPHTTPLIB_TEST SQLite::SQLite3 hestia_warnings)
target_compile_definitions(serve_hostile_e2e_tests PRIVATE HESTIA_BIN="$<TARGET_FILE:hestia>"
  HESTIA_FACTS_DIR="${PROJECT_SOURCE_DIR}/facts")
add_dependencies(serve_hostile_e2e_tests hestia)
gtest_discover_tests(serve_hostile_e2e_tests TEST_PREFIX "serve." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 180)
# Its limits in process: rate text, token buckets, the connection watch on
# loopback sockets (serve_limits_test.cpp).
add_executable(app_serve_limits_tests serve_limits_test.cpp)
target_link_libraries(app_serve_limits_tests PRIVATE hestia_app GTest::gtest GTest::gtest_main hestia_warnings)
gtest_discover_tests(app_serve_limits_tests TEST_PREFIX "app." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
# The event feed in process: a slow stream dropped (serve_events_test.cpp).
add_executable(app_event_feed_tests serve_events_test.cpp)
target_link_libraries(app_event_feed_tests PRIVATE hestia_app PkgConfig::CPPHTTPLIB_TEST GTest::gtest GTest::gtest_main
  hestia_warnings)
gtest_discover_tests(app_event_feed_tests TEST_PREFIX "app." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
# GET /api/v1/openapi.json against `hestia serve --routes` and the real
# answers of every operation (python3-jsonschema, scripts/install-deps.sh).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME serve.OpenApiDescribesEveryRouteAndEveryAnswerMatches
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/serve_openapi_test.py $<TARGET_FILE:hestia>
          ${PROJECT_SOURCE_DIR}/facts)
set_tests_properties(serve.OpenApiDescribesEveryRouteAndEveryAnswerMatches PROPERTIES TIMEOUT 180)
# `hestia serve`'s heavy endpoints, GET /api/v1/plan and POST
# /api/v1/observations/cloud (serve_heavy_e2e_test.cpp), against `hestia
# plan` and `hestia perceive`; the clouds are perception's synthetic scenes.
add_executable(serve_heavy_e2e_tests serve_heavy_e2e_test.cpp)
target_include_directories(serve_heavy_e2e_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/perception/scene)
target_link_libraries(serve_heavy_e2e_tests PRIVATE GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json
  PkgConfig::CPPHTTPLIB_TEST hestia_synthetic_scene hestia_warnings)
target_compile_definitions(serve_heavy_e2e_tests PRIVATE HESTIA_BIN="$<TARGET_FILE:hestia>"
  HESTIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(serve_heavy_e2e_tests hestia)
gtest_discover_tests(serve_heavy_e2e_tests TEST_PREFIX "serve." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 180)
# The same routes in a server without the heavy handlers (hestia_app only,
# and the heavy commands' options, as the light binary and the fuzz target):
# 501 not_available, in process.
add_executable(app_serve_heavy_absent_tests serve_heavy_absent_test.cpp)
target_link_libraries(app_serve_heavy_absent_tests PRIVATE hestia_app_heavy_cli hestia_app hestia_test_support GTest::gtest GTest::gtest_main
  nlohmann_json::nlohmann_json PkgConfig::CPPHTTPLIB_TEST hestia_warnings)
gtest_discover_tests(app_serve_heavy_absent_tests TEST_PREFIX "app." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
