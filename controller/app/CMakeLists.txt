# The command-line application: `hestia` and `hestia-full` (why two:
# heavy.hpp; how a subcommand is written and compiled: subcommand.hpp).
#
#   hestia_app            the dispatcher, the light commands, the console and
#                         the shared parts; linked into both executables
#   hestia_app_heavy_cli  the heavy commands' options only (HESTIA_FULL_BINARY=0),
#                         for `hestia`, which hands them to hestia-full
#   hestia_app_heavy      the heavy commands whole (HESTIA_FULL_BINARY=1) and
#                         the shared parts they need, for `hestia-full`
set(HESTIA_LIGHT_COMMANDS
  commands/route.cpp commands/query.cpp commands/check.cpp commands/test.cpp commands/door.cpp
  commands/state.cpp commands/log.cpp commands/waypoints.cpp commands/console.cpp commands/hazards.cpp
  commands/serve.cpp commands/token.cpp)
# `run` is heavy only with --png (Weight::HeavyWithOptions): compiled twice
# like the heavy commands, its light run is in both binaries.
set(HESTIA_HEAVY_COMMANDS
  commands/plan.cpp commands/map.cpp commands/map_rooms.cpp commands/map_octomap.cpp commands/people.cpp
  commands/perceive.cpp commands/demo.cpp commands/run.cpp)
set(HESTIA_APP_INCLUDES ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/shared
  ${CMAKE_CURRENT_SOURCE_DIR}/console)

add_library(hestia_app STATIC
  dispatch.cpp ${HESTIA_LIGHT_COMMANDS}
  shared/command.cpp shared/errors.cpp shared/route_answer.cpp shared/time_text.cpp shared/json_value.cpp
  shared/house_test_run.cpp shared/play_script.cpp shared/hazard_shapes.cpp shared/text_width.cpp
  shared/state_json.cpp shared/answers.cpp shared/split.cpp shared/temp_dir.cpp shared/retention.cpp console/console.cpp console/console_edit.cpp serve/server.cpp serve/tokens.cpp
  serve/heavy_endpoints.cpp)
target_include_directories(hestia_app PUBLIC ${HESTIA_APP_INCLUDES})
target_link_libraries(hestia_app
  PUBLIC hestia::controller hestia::kb
  PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json yaml-cpp hestia_warnings)
# The console's line editing: libedit (BSD licence; GNU readline is GPL).
pkg_check_modules(LIBEDIT REQUIRED IMPORTED_TARGET libedit)
target_link_libraries(hestia_app PRIVATE PkgConfig::LIBEDIT)
# hestia serve's live event stream (GET /api/v1/events).
target_sources(hestia_app PRIVATE serve/events.cpp serve/server_log.cpp serve/log_retention.cpp serve/loop.cpp)
# hestia serve (issue #15): cpp-httplib (Debian builds it as a shared
# library, with OpenSSL), libsodium for the tokens (random bits, their
# hash), sqlite for the tokens file. All light: no OpenCV/PCL/OMPL.
pkg_check_modules(CPPHTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
pkg_check_modules(LIBSODIUM REQUIRED IMPORTED_TARGET libsodium)
find_package(SQLite3 REQUIRED)
target_link_libraries(hestia_app PRIVATE PkgConfig::CPPHTTPLIB PkgConfig::LIBSODIUM SQLite::SQLite3)
# GET /api/v1/openapi.json: serve/openapi.json embedded as a string at build
# time (a change to it re-runs CMake, which writes the source again).
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/serve/openapi.json HESTIA_OPENAPI_TEXT)
configure_file(serve/openapi.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/serve/openapi.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/serve/openapi.json)
target_sources(hestia_app PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/serve/openapi.cpp serve/endpoints.cpp)
# The description is one raw string of more than 64 KiB, which clang's
# -Wpedantic (the fuzz build) flags as longer than C++ promises to support;
# GCC and clang both compile it.
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/serve/openapi.cpp PROPERTIES
  COMPILE_OPTIONS -Wno-overlength-strings SKIP_UNITY_BUILD_INCLUSION ON)
# Its limits on clients: request deadlines, byte budgets, rate limits.
target_sources(hestia_app PRIVATE serve/limits.cpp)
# (Alone: its <linux/tcp.h> clashes with the <netinet/tcp.h> of httplib.h.)
set_source_files_properties(serve/limits.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(hestia_app PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/serve)

# Every file that registers options includes CLI11 (header-only, seconds per
# translation unit): each target compiles its registering files as one unit.
# Each command keeps its helpers in its own namespace, so they can share one.
set_target_properties(hestia_app PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
set_source_files_properties(dispatch.cpp shared/command.cpp ${HESTIA_LIGHT_COMMANDS}
  PROPERTIES UNITY_GROUP cli_registration)

add_library(hestia_app_heavy_cli OBJECT ${HESTIA_HEAVY_COMMANDS})
target_compile_definitions(hestia_app_heavy_cli PRIVATE HESTIA_FULL_BINARY=0)
target_link_libraries(hestia_app_heavy_cli PRIVATE hestia_app CLI11::CLI11 hestia_warnings)
set_target_properties(hestia_app_heavy_cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
# (Source properties are per folder: the group and the definition below hold
# for both targets that compile these files.)
set_source_files_properties(${HESTIA_HEAVY_COMMANDS} PROPERTIES UNITY_GROUP heavy_commands)

add_library(hestia_app_heavy OBJECT ${HESTIA_HEAVY_COMMANDS} shared/house_picture.cpp shared/plan_answer.cpp
  shared/perceive_run.cpp
  serve/heavy_handlers.cpp)  # hestia serve's heavy endpoints (serve/heavy_endpoints.hpp)
target_compile_definitions(hestia_app_heavy PRIVATE HESTIA_FULL_BINARY=1)
find_package(OpenCV 4 REQUIRED COMPONENTS videoio)
target_link_libraries(hestia_app_heavy
  PUBLIC hestia_app hestia::navigation
         hestia::perception_people opencv_videoio  # hestia people (issue #8)
         hestia::perception::scene                 # hestia perceive (issue #7)
  PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json hestia_warnings
          PkgConfig::CPPHTTPLIB)  # serve/heavy_handlers.cpp: httplib's types with hestia_app's definitions
set_target_properties(hestia_app_heavy PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)

# Both executables stay where they always were, build/controller/, which the
# README and scripts/demo.sh name.
add_executable(hestia-full main.cpp)
target_compile_definitions(hestia-full PRIVATE HESTIA_FULL_BINARY=1)
target_link_libraries(hestia-full PRIVATE hestia_app_heavy hestia_app hestia_warnings)

# The light binary: heavy commands are handed to hestia-full, so building
# hestia always builds its partner too.
add_executable(hestia main.cpp)
target_compile_definitions(hestia PRIVATE HESTIA_FULL_BINARY=0)
target_link_libraries(hestia PRIVATE hestia_app_heavy_cli hestia_app hestia_warnings)
set_target_properties(hestia hestia-full PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/..)
add_dependencies(hestia hestia-full hestia_rules_state)
add_dependencies(hestia-full hestia_rules_state)
