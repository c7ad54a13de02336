# hestia::perception::image: the size an image file declares, read from its
# header before any decoder sees the file, and the most pixels its bytes can
# hold. Every reader of outside images bounds them with it (people's
# read_image and navigation's map loader): OpenCV allocates what a header
# declares, so a few bytes can cost gigabytes. Plain C++, no OpenCV.
add_library(hestia_image_header src/declared_size.cpp)
add_library(hestia::perception::image ALIAS hestia_image_header)
# Installed with hestia::navigation, which links it (cmake/install.cmake).
target_include_directories(hestia_image_header PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(hestia_image_header PRIVATE $<BUILD_INTERFACE:hestia_warnings>)
