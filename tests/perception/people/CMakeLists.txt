# Tests of perception/people (issue #8): the library and the `hestia people`
# commands end to end. Tests on AT&T/ORL faces skip when ../shared/data/faces
# is absent.
add_executable(people_tests protocol_test.cpp household_test.cpp library_test.cpp cohort_test.cpp)
target_link_libraries(people_tests PRIVATE hestia::perception_people GTest::gtest GTest::gtest_main hestia_warnings)
target_compile_definitions(people_tests PRIVATE HESTIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(people_tests TEST_PREFIX "people." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# The real `hestia people` commands (exit codes, text, --json, the state file's bytes).
find_package(OpenCV 4 REQUIRED COMPONENTS videoio)
add_executable(people_e2e_tests people_e2e_test.cpp)
target_include_directories(people_e2e_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/controller)
target_link_libraries(people_e2e_tests PRIVATE GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json
  opencv_core opencv_imgcodecs opencv_imgproc opencv_videoio hestia_warnings)
target_include_directories(people_e2e_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(people_e2e_tests PRIVATE
  HESTIA_BIN="$<TARGET_FILE:hestia>"
  HESTIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(people_e2e_tests hestia)
gtest_discover_tests(people_e2e_tests TEST_PREFIX "people.cli." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# Faces in whole frames (issue #18): ORL faces composited into the colour
# images of the PCL clouds in ../shared/data/pcl (read with PCL's pcd_io).
find_package(PkgConfig REQUIRED)
pkg_check_modules(PEOPLE_PCL_IO REQUIRED pcl_io)
add_executable(people_frames_tests frames_test.cpp)
target_include_directories(people_frames_tests SYSTEM PRIVATE ${PEOPLE_PCL_IO_INCLUDE_DIRS})
target_link_libraries(people_frames_tests PRIVATE hestia::perception_people pcl_io pcl_common GTest::gtest
  GTest::gtest_main hestia_warnings)
target_compile_definitions(people_frames_tests PRIVATE HESTIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(people_frames_tests TEST_PREFIX "people." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# read_image's bounds (size, declared pixels) before decoding (issue #16).
add_executable(people_image_tests image_read_test.cpp)
target_link_libraries(people_image_tests PRIVATE hestia::perception_people GTest::gtest GTest::gtest_main hestia_warnings)
gtest_discover_tests(people_image_tests TEST_PREFIX "people." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# ResnetExtractor (issue #18) against face-api.js's own forward pass in node.
add_executable(people_resnet_tests resnet_test.cpp)
target_link_libraries(people_resnet_tests PRIVATE hestia::perception_people nlohmann_json::nlohmann_json GTest::gtest
  GTest::gtest_main hestia_warnings)
target_compile_definitions(people_resnet_tests PRIVATE HESTIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(people_resnet_tests TEST_PREFIX "people." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
