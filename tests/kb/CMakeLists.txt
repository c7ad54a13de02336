# plunit: one ctest entry per rule module's .plt file, run inside the real
# embedded engine (the routing rules need its foreign predicates).
add_executable(plunit_runner plunit_runner.cpp)
target_link_libraries(plunit_runner PRIVATE hestia::kb hestia_warnings)
target_compile_definitions(plunit_runner PRIVATE HESTIA_TEST_PROLOG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/prolog")
foreach(plt ${HESTIA_PLUNIT_FILES})
  get_filename_component(name ${plt} NAME_WE)
  add_test(NAME plunit.${name} COMMAND plunit_runner ${plt})
endforeach()

# GoogleTest for the C++ API (engine_test.cpp, route_graph_test.cpp, ...).
file(GLOB KB_GTEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(KB_GTEST_SOURCES)
  add_executable(kb_tests ${KB_GTEST_SOURCES})
  target_link_libraries(kb_tests PRIVATE hestia::kb GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json
                                         hestia_warnings)
  target_compile_definitions(kb_tests PRIVATE HESTIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(kb_tests TEST_PREFIX "kb." DISCOVERY_TIMEOUT 60)
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/crash.cmake)
