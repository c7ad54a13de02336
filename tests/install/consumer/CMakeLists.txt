# A project of its own that uses an installed Hestia, as another project
# would: find_package(Hestia) and its imported targets. Built and run by
# tests/install/install_test.sh against a temp prefix.
cmake_minimum_required(VERSION 3.25)
project(hestia_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(Hestia 0.1 REQUIRED)
add_executable(hestia-consumer main.cpp)
target_link_libraries(hestia-consumer PRIVATE hestia::kb hestia::navigation)
install(TARGETS hestia-consumer RUNTIME DESTINATION bin)
message(STATUS "Hestia ${Hestia_VERSION}, data in ${Hestia_DATA_DIR}")
