# hestia::perception scene: hazards, doors and objects from point clouds (issue #7).
# PCL is confined to src/pcl_ops.cpp and src/pcd_io.cpp, OpenCV to
# src/zones.cpp; the public headers use plain structs only.
# PCL through pkg-config (its CMake config drags in VTK, whose MPI target
# needs the C language); only the libraries used are linked.
pkg_check_modules(PCL_COMMON REQUIRED pcl_common)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_library(hestia_perception_scene
  src/pcd_io.cpp src/pcl_ops.cpp src/zones.cpp src/ogt.cpp src/euclidean_grid.cpp src/doors.cpp src/superficial.cpp src/object_map.cpp
  src/detections_io.cpp)
add_library(hestia::perception::scene ALIAS hestia_perception_scene)
target_include_directories(hestia_perception_scene PUBLIC include PRIVATE src)
target_include_directories(hestia_perception_scene SYSTEM PRIVATE ${PCL_COMMON_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(hestia_perception_scene
  PRIVATE hestia::perception::pcd pcl_segmentation pcl_filters pcl_sample_consensus pcl_search pcl_kdtree pcl_io pcl_common opencv_core opencv_imgproc Eigen3::Eigen
          nlohmann_json::nlohmann_json hestia_warnings)
