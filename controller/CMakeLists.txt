# hestia::controller — CLI wiring (and, later, the scheduler and console).
add_library(hestia_controller src/cli.cpp src/command.cpp src/state_commands.cpp src/waypoint_commands.cpp src/nav_commands.cpp src/console.cpp src/console_edit.cpp src/json_value.cpp)
add_library(hestia::controller ALIAS hestia_controller)
target_include_directories(hestia_controller PUBLIC include PRIVATE src)
target_link_libraries(hestia_controller
  PUBLIC hestia::kb
  PRIVATE hestia::navigation
  PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json yaml-cpp hestia_warnings)

# The console's line editing: libedit (BSD licence; GNU readline is GPL).
pkg_check_modules(LIBEDIT REQUIRED IMPORTED_TARGET libedit)
target_link_libraries(hestia_controller PRIVATE PkgConfig::LIBEDIT)

add_executable(hestia src/main.cpp)
target_link_libraries(hestia PRIVATE hestia::controller hestia_warnings)

# The controller loop (issue #5): scheduler, simulated base, localization,
# task scripts, hestia run and hestia demo.
target_sources(hestia_controller PRIVATE
  src/sim_base.cpp src/localization.cpp src/script.cpp src/scheduler.cpp
  src/run_cli.cpp src/run_commands.cpp src/demo_commands.cpp)
set_source_files_properties(src/demo_commands.cpp PROPERTIES
  COMPILE_DEFINITIONS HESTIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
