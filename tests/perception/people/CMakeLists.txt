# Tests of perception/people (issue #8): the library and the `hestia people`
# commands end to end. Tests on AT&T/ORL faces skip when ../shared/data/faces
# is absent.
add_executable(people_tests protocol_test.cpp library_test.cpp)
target_link_libraries(people_tests PRIVATE hestia::perception_people GTest::gtest GTest::gtest_main hestia_warnings)
target_compile_definitions(people_tests PRIVATE HESTIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(people_tests TEST_PREFIX "people." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
