cmake_minimum_required(VERSION 3.25)
project(hestia VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
# Line tables only (-g1) instead of full debug info: backtraces, perf and
# sanitizer reports keep file:line, and the template-heavy files (CLI11,
# gtest, PCL) compile 25-40% faster (measured on two files, user time).
if(CMAKE_CXX_FLAGS_RELWITHDEBINFO STREQUAL "-O2 -g -DNDEBUG")
  set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g1 -DNDEBUG" CACHE STRING "RelWithDebInfo flags" FORCE)
endif()

option(HESTIA_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
# HESTIA_SANITIZE: OFF; ON (or address): AddressSanitizer and
# UndefinedBehaviorSanitizer; thread: ThreadSanitizer (scripts/test.sh
# builds only the server's concurrency tests with it, docs/testing.md).
set(HESTIA_SANITIZE OFF CACHE STRING "Sanitizers: OFF, ON or address (ASan + UBSan), thread (TSan)")
set_property(CACHE HESTIA_SANITIZE PROPERTY STRINGS OFF ON address thread)
option(HESTIA_BENCH "Build the benchmarks under bench/" ON)
# libFuzzer targets (tests/fuzz, docs/fuzzing.md): needs clang; turns the
# sanitizers on and gives every Hestia file libFuzzer's coverage hooks.
option(HESTIA_FUZZ "Build the libFuzzer targets under tests/fuzz (clang; implies HESTIA_SANITIZE)" OFF)
if(HESTIA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HESTIA_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(HESTIA_SANITIZE ON CACHE STRING "" FORCE)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# Warnings apply to Hestia's own targets only (hestia_warnings), never to
# the system headers of PCL, OpenCV and friends.
add_library(hestia_warnings INTERFACE)
target_compile_options(hestia_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
if(HESTIA_WERROR)
  # GCC 12 at -O3 reports -Wrestrict inside libstdc++'s std::string code
  # (a known false positive, GCC bug 105329): kept a warning, not an error.
  target_compile_options(hestia_warnings INTERFACE -Werror $<$<CXX_COMPILER_ID:GNU>:-Wno-error=restrict>)
endif()
if(HESTIA_SANITIZE STREQUAL "thread")
  # Only Hestia's code is instrumented; what TSan cannot see inside
  # SWI-Prolog, sqlite and cpp-httplib is in tests/tsan/suppressions.txt.
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(HESTIA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Eigen stops trusting malloc's 16-byte alignment when it sees
  # __SANITIZE_ADDRESS__ and then over-aligns by hand; PCL's libraries were
  # built without ASan and free those blocks with plain free(): ASan reported
  # bad-free inside RANSAC. ASan's malloc is 16-byte aligned on x86-64 (PCL
  # relies on that already), so Eigen is told so.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(SWIPL REQUIRED IMPORTED_TARGET swipl)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(yaml-cpp REQUIRED)

include(GNUInstallDirs)
enable_testing()

add_subdirectory(kb)
add_subdirectory(navigation)
add_subdirectory(perception)
add_subdirectory(controller)
add_subdirectory(tests)
if(HESTIA_BENCH)
  add_subdirectory(bench)
endif()
include(cmake/install.cmake)  # cmake --install, find_package(Hestia), cpack -G DEB
