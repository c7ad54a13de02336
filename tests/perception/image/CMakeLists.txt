# The shared image header check (perception/image): declared sizes and the
# pixels a file can hold, against OpenCV's own encoders.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs)
add_executable(image_header_tests declared_size_test.cpp)
target_include_directories(image_header_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(image_header_tests PRIVATE hestia::perception::image opencv_core opencv_imgcodecs
  GTest::gtest GTest::gtest_main hestia_warnings)
gtest_discover_tests(image_header_tests TEST_PREFIX "perception.image." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
