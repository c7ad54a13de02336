# hestia::kb — the embedded SWI-Prolog engine, the rule modules' foreign
# predicates, and the route graph.
add_library(hestia_kb
  src/engine.cpp
  src/value.cpp
  src/route_graph.cpp
  src/prolog_graph.cpp
  src/limit_scan.cpp
  src/time_zone.cpp
  src/sqlite.cpp
  src/state_schema.cpp
  src/state_store.cpp
  src/hazard_shape.cpp
  src/knowledge_base.cpp
  src/api.cpp
  src/resources.cpp
)
add_library(hestia::kb ALIAS hestia_kb)
target_include_directories(hestia_kb PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
find_package(SQLite3 REQUIRED)
# Time zones (tasks in the house's local time): Howard Hinnant's date
# library over the system's tz database (time_zone.hpp).
find_package(date REQUIRED)
target_link_libraries(hestia_kb PUBLIC PkgConfig::SWIPL PRIVATE date::date-tz SQLite::SQLite3 nlohmann_json::nlohmann_json $<BUILD_INTERFACE:hestia_warnings>)

# Each rule module's plunit file is its own ctest entry (see tests/kb).
file(GLOB HESTIA_PLUNIT_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/prolog/*.plt)
set(HESTIA_PLUNIT_FILES ${HESTIA_PLUNIT_FILES} PARENT_SCOPE)

# The rules, compiled once at build time into a saved state that every
# start of the engine loads instead of the sources (Engine::rules_state()).
set(HESTIA_RULES_STATE_FILE ${CMAKE_CURRENT_BINARY_DIR}/hestia-rules.prc CACHE INTERNAL "the build's saved rules state")
file(GLOB HESTIA_RULE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/prolog/*.pl)
add_executable(hestia-rules-state tools/make_rules_state.cpp)
target_link_libraries(hestia-rules-state PRIVATE hestia_kb hestia_warnings)
add_custom_command(OUTPUT ${HESTIA_RULES_STATE_FILE}
  # In the sanitizer build: SWI-Prolog keeps its tables until exit, which
  # LeakSanitizer would report (as scripts/test.sh says for the tests).
  # In the ThreadSanitizer build, what TSan cannot judge inside SWI-Prolog
  # is suppressed as for the tests (tests/tsan/suppressions.txt).
  COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0:use_sigaltstack=0
          TSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/tsan/suppressions.txt
          $<TARGET_FILE:hestia-rules-state> ${HESTIA_RULES_STATE_FILE}
  DEPENDS hestia-rules-state ${HESTIA_RULE_SOURCES}
  COMMENT "Saving the rule modules as a SWI-Prolog state")
add_custom_target(hestia_rules_state ALL DEPENDS ${HESTIA_RULES_STATE_FILE})

# How binaries in this build tree find the rules, their state, the houses
# and the examples (hestia/kb/resources.hpp): a file next to them, not a
# path compiled in, so the same binaries work when installed.
file(CONFIGURE OUTPUT ${PROJECT_BINARY_DIR}/hestia-resources.txt CONTENT [[
# Written by CMake (kb/CMakeLists.txt): where the binaries of this build
# tree find their data files. See kb/include/hestia/kb/resources.hpp.
rules=${CMAKE_CURRENT_SOURCE_DIR}/prolog
rules_state=${HESTIA_RULES_STATE_FILE}
facts=${PROJECT_SOURCE_DIR}/facts
examples=${PROJECT_SOURCE_DIR}/examples
people_cohort=${PROJECT_SOURCE_DIR}/data/people/cohort
people_model=${PROJECT_BINARY_DIR}/share/hestia/people/model
]])
