# The server's concurrency in one process (serve_concurrency_test.cpp):
# run_server on a thread, many clients, streams and a SIGTERM. Built in
# every configuration; scripts/test.sh's ThreadSanitizer stage builds and
# runs it (with the in-process tests of the event feed and the limits)
# under -DHESTIA_SANITIZE=thread, with suppressions.txt (docs/testing.md).
pkg_check_modules(CPPHTTPLIB_TSAN REQUIRED IMPORTED_TARGET cpp-httplib)
add_executable(serve_tsan_tests serve_concurrency_test.cpp)
target_include_directories(serve_tsan_tests PRIVATE ${PROJECT_SOURCE_DIR}/controller/app/serve
  ${PROJECT_SOURCE_DIR}/tests/controller)
# run_server opens the knowledge base through Command, whose translation
# unit (the CLI registration group) names every subcommand: the heavy ones'
# options come with it, as in `hestia` (no OpenCV, PCL or OMPL).
target_link_libraries(serve_tsan_tests PRIVATE hestia_app_heavy_cli hestia_app PkgConfig::CPPHTTPLIB_TSAN hestia_test_support GTest::gtest GTest::gtest_main
  nlohmann_json::nlohmann_json hestia_warnings)
# HESTIA_BIN: serve_process.hpp (its EventStream is used) names the binary for
# its Server, which these tests do not start.
target_compile_definitions(serve_tsan_tests PRIVATE HESTIA_BIN="$<TARGET_FILE:hestia>" HESTIA_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/examples/scripts"
  HESTIA_FACTS_DIR="${PROJECT_SOURCE_DIR}/facts")
gtest_discover_tests(serve_tsan_tests TEST_PREFIX "tsan." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
