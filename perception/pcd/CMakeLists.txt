# hestia::perception::pcd: the PCD header check that every reader of PCD
# files runs before PCL sees the file (perception/scene's load_pcd and
# navigation's read_pcd). Plain C++, no PCL: navigation links it without
# linking the scene part.
add_library(hestia_pcd_header src/pcd_header.cpp)
add_library(hestia::perception::pcd ALIAS hestia_pcd_header)
# Installed with hestia::navigation, which links it (cmake/install.cmake).
target_include_directories(hestia_pcd_header PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(hestia_pcd_header PRIVATE $<BUILD_INTERFACE:hestia_warnings>)
