# hestia::controller: CLI wiring, the console, the commands over the
# knowledge base; and, in hestia-full only, the commands over navigation
# and perception. Why two executables: src/heavy.hpp.
add_library(hestia_controller
  src/cli.cpp src/command.cpp src/state_commands.cpp src/waypoint_commands.cpp
  src/house_test_commands.cpp
  src/console.cpp src/console_edit.cpp src/json_value.cpp
  src/nav_cli.cpp src/people_cli.cpp src/perceive_cli.cpp src/hazards_cli.cpp src/hazards_commands.cpp
  src/map_rooms_cli.cpp src/map_octomap_cli.cpp
  # the controller loop (issue #5): scheduler, simulated base, localization,
  # task scripts, hestia run
  src/sim_base.cpp src/localization.cpp src/script.cpp src/scheduler.cpp src/route.cpp
  src/run_cli.cpp src/run_commands.cpp)
add_library(hestia::controller ALIAS hestia_controller)
# The option registrations all include CLI11 (header-only, seconds per
# translation unit): compiled as one unit. The other sources build as usual.
set_target_properties(hestia_controller PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
set_source_files_properties(src/cli.cpp src/nav_cli.cpp src/people_cli.cpp src/perceive_cli.cpp
  src/hazards_cli.cpp src/map_rooms_cli.cpp src/map_octomap_cli.cpp src/run_cli.cpp
  TARGET_DIRECTORY hestia_controller PROPERTIES UNITY_GROUP cli_registration)
target_include_directories(hestia_controller PUBLIC include PRIVATE src)
target_link_libraries(hestia_controller
  PUBLIC hestia::kb
  PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json yaml-cpp hestia_warnings)

# The console's line editing: libedit (BSD licence; GNU readline is GPL).
pkg_check_modules(LIBEDIT REQUIRED IMPORTED_TARGET libedit)
target_link_libraries(hestia_controller PRIVATE PkgConfig::LIBEDIT)

# The implementations of the heavy commands. An object library, so that
# every object is linked into hestia-full whatever the link order.
add_library(hestia_controller_heavy OBJECT src/nav_commands.cpp src/people_commands.cpp
  src/perceive_commands.cpp src/map_rooms_commands.cpp src/map_octomap_commands.cpp
  src/demo_commands.cpp)
target_include_directories(hestia_controller_heavy PRIVATE src)
find_package(OpenCV 4 REQUIRED COMPONENTS videoio)
target_link_libraries(hestia_controller_heavy
  PUBLIC hestia::controller hestia::navigation
         hestia::perception_people opencv_videoio  # hestia people (issue #8)
         hestia::perception::scene                 # hestia perceive (issue #7)
  PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json hestia_warnings)

add_executable(hestia-full src/main.cpp)
target_link_libraries(hestia-full PRIVATE hestia_controller_heavy hestia::controller hestia_warnings)

# The light binary: heavy commands are handed to hestia-full, so building
# hestia always builds its partner too.
add_executable(hestia src/main.cpp src/forward_heavy.cpp)
target_include_directories(hestia PRIVATE src)
target_link_libraries(hestia PRIVATE hestia::controller CLI11::CLI11 hestia_warnings)
add_dependencies(hestia hestia-full hestia_rules_state)
add_dependencies(hestia-full hestia_rules_state)
