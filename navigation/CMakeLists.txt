# hestia::navigation — occupancy maps (ROS map_server YAML + PGM/PNG),
# OMPL path planning with hazard keep-outs, pictures of the house.
# Takes plain structs only: it does not depend on hestia::kb.
# freetype (Debian's libopencv-contrib-dev) draws UTF-8 names in pictures.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs freetype)
find_package(yaml-cpp REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
include(${PROJECT_SOURCE_DIR}/cmake/HestiaOmpl.cmake)  # the target hestia_ompl

add_library(hestia_navigation src/map.cpp src/planner.cpp src/render.cpp src/rooms.cpp)
add_library(hestia::navigation ALIAS hestia_navigation)
target_include_directories(hestia_navigation PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(hestia_navigation SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(hestia_navigation
  PUBLIC opencv_core opencv_imgproc opencv_imgcodecs
  PRIVATE hestia::perception::image opencv_freetype hestia_ompl yaml-cpp Eigen3::Eigen $<BUILD_INTERFACE:hestia_warnings>)

# OctoMap from point clouds (octomap.cpp) and PCD reading (pcd_io.cpp, the
# only file here that includes PCL: its headers are slow to compile).
find_package(octomap REQUIRED)
# PCL through pkg-config: its CMake config drags in VTK, which needs the C
# language for MPI. Only pcl_io and pcl_common are linked (pkg-config's
# pcl_io would add OpenNI too).
pkg_check_modules(PCL_IO REQUIRED pcl_io)
target_sources(hestia_navigation PRIVATE src/octomap.cpp src/pcd_io.cpp)
target_include_directories(hestia_navigation SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS} ${PCL_IO_INCLUDE_DIRS})
target_link_libraries(hestia_navigation PUBLIC ${OCTOMAP_LIBRARIES} PRIVATE hestia::perception::pcd pcl_io pcl_common)
