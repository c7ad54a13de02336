add_executable(hestia src/main.cpp)
target_link_libraries(hestia PRIVATE hestia::kb CLI11::CLI11 nlohmann_json::nlohmann_json hestia_warnings)
