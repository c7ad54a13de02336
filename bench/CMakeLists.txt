# Google Benchmark programs (not tests: no ctest entries). Results and how
# to rerun them: docs/benchmarks.md.
find_package(benchmark REQUIRED)

add_library(hestia_house_gen STATIC house_gen.cpp)
target_include_directories(hestia_house_gen PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hestia_house_gen PRIVATE hestia_warnings)

add_executable(route_bench route_bench.cpp)
target_link_libraries(route_bench PRIVATE hestia_house_gen hestia::kb Boost::headers
                      benchmark::benchmark hestia_warnings)
target_compile_definitions(route_bench PRIVATE HESTIA_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# Console start-up to the first prompt, against swipl -q -g halt.
add_executable(console_bench console_bench.cpp)
target_link_libraries(console_bench PRIVATE benchmark::benchmark util hestia_warnings)
target_compile_definitions(console_bench PRIVATE HESTIA_BIN="$<TARGET_FILE:hestia>")
add_dependencies(console_bench hestia)

# hestia people (issue #8): enrolment, identification and model update on
# AT&T/ORL faces, against OpenCV contrib's LBPH recogniser in the same run.
find_package(OpenCV 4 REQUIRED COMPONENTS face)
add_executable(people_bench people_bench.cpp)
target_link_libraries(people_bench PRIVATE hestia::perception_people opencv_face benchmark::benchmark hestia_warnings)
target_compile_definitions(people_bench PRIVATE HESTIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# OGT: the fast path against the plain PCL pipeline on synthetic frames (issue #7).
add_executable(perception_bench perception_bench.cpp)
target_link_libraries(perception_bench PRIVATE hestia_synthetic_scene hestia_real_scenes hestia::perception::scene
                      benchmark::benchmark hestia_warnings)
target_compile_definitions(perception_bench PRIVATE HESTIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Navigation: segment planning on the AWS house against raw RRTConnect and
# the grid optimum; OctoMap insertion against plain insertPointCloud.
add_executable(nav_bench nav_bench.cpp)
target_link_libraries(nav_bench PRIVATE hestia::navigation hestia_depth_room benchmark::benchmark hestia_warnings)
target_compile_definitions(nav_bench PRIVATE HESTIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The controller: hestia demo end to end against hestia route, and the loop in-process.
add_executable(controller_bench controller_bench.cpp)
target_include_directories(controller_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/controller)
target_link_libraries(controller_bench PRIVATE hestia::controller benchmark::benchmark hestia_warnings)
target_compile_definitions(controller_bench PRIVATE HESTIA_BIN="$<TARGET_FILE:hestia>"
                           HESTIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(controller_bench hestia)

# hestia serve's event stream (issue #15): PUT door change -> event, and a
# CLI change on the same state file -> event, against the server binary.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPPHTTPLIB_BENCH REQUIRED IMPORTED_TARGET cpp-httplib)
add_executable(serve_events_bench serve_events_bench.cpp)
target_include_directories(serve_events_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/controller)
target_link_libraries(serve_events_bench PRIVATE PkgConfig::CPPHTTPLIB_BENCH nlohmann_json::nlohmann_json
                      benchmark::benchmark hestia_warnings)
target_compile_definitions(serve_events_bench PRIVATE HESTIA_BIN="$<TARGET_FILE:hestia>")
add_dependencies(serve_events_bench hestia)

# hestia serve under load (issue #15): 50 clients (90 % routes, 10 % door
# changes) with 50 open event streams, closed and open loop, on the thesis
# house and a generated 10 000-node one; a fresh `hestia route` process in
# the same run; the soak (--soak=N) with the server's resident memory.
add_executable(serve_load_bench serve_load_bench.cpp)
target_include_directories(serve_load_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/controller)
target_link_libraries(serve_load_bench PRIVATE hestia_house_gen PkgConfig::CPPHTTPLIB_BENCH nlohmann_json::nlohmann_json
                      benchmark::benchmark hestia_warnings)
target_compile_definitions(serve_load_bench PRIVATE HESTIA_BIN="$<TARGET_FILE:hestia>")
add_dependencies(serve_load_bench hestia)
