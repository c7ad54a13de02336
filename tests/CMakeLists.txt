find_package(GTest REQUIRED)
include(GoogleTest)

# Headers shared by tests of several folders (support/).
add_library(hestia_test_support INTERFACE)
target_include_directories(hestia_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)

# Each subfolder mirrors a top-level folder of the project.
add_subdirectory(kb)
add_subdirectory(controller)
add_subdirectory(navigation)
add_subdirectory(perception)
add_subdirectory(install)
add_subdirectory(fuzz)
add_subdirectory(tsan)
