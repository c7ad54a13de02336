find_package(GTest REQUIRED)
include(GoogleTest)

# Each subfolder mirrors a top-level folder of the project.
add_subdirectory(kb)
add_subdirectory(controller)
add_subdirectory(navigation)
add_subdirectory(perception)
add_subdirectory(install)
add_subdirectory(fuzz)
add_subdirectory(tsan)
