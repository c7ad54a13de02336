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

# The controller: hestia demo end to end against hestia route, and the loop in-process.
add_executable(controller_bench controller_bench.cpp)
target_include_directories(controller_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/controller)
target_link_libraries(controller_bench PRIVATE hestia::controller benchmark::benchmark hestia_warnings)
target_compile_definitions(controller_bench PRIVATE HESTIA_BIN="$<TARGET_FILE:hestia>"
                           HESTIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(controller_bench hestia)
