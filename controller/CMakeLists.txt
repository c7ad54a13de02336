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

# hestia map rooms (navigation: room segmentation, draft facts).
target_sources(hestia_controller PRIVATE src/map_rooms_cli.cpp src/map_rooms_commands.cpp)

# hestia map octomap (navigation: OctoMap from point clouds, 2D projection).
target_sources(hestia_controller PRIVATE src/map_octomap_cli.cpp src/map_octomap_commands.cpp)
