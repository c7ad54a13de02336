# hestia::controller: the controller library (issue #5): the scheduler, task
# scripts, localization, the simulated base and its clock. The command-line
# application over it (hestia, hestia-full) is in app/.
add_library(hestia_controller
  src/sim_base.cpp src/localization.cpp src/script.cpp src/scheduler.cpp src/route.cpp src/clock.cpp)
add_library(hestia::controller ALIAS hestia_controller)
target_include_directories(hestia_controller PUBLIC include)
target_link_libraries(hestia_controller
  PUBLIC hestia::kb
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE hestia_warnings)

add_subdirectory(app)
