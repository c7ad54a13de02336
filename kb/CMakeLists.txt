# hestia::kb — the embedded SWI-Prolog engine, the rule modules' foreign
# predicates, and the route graph.
add_library(hestia_kb
  src/engine.cpp
  src/value.cpp
  src/route_graph.cpp
  src/prolog_graph.cpp
  src/limit_scan.cpp
  src/state_store.cpp
  src/knowledge_base.cpp
)
add_library(hestia::kb ALIAS hestia_kb)
target_include_directories(hestia_kb PUBLIC include)
find_package(SQLite3 REQUIRED)
target_link_libraries(hestia_kb PUBLIC PkgConfig::SWIPL PRIVATE SQLite::SQLite3 hestia_warnings)
target_compile_definitions(hestia_kb PRIVATE HESTIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Each rule module's plunit file is its own ctest entry (see tests/kb).
file(GLOB HESTIA_PLUNIT_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/prolog/*.plt)
set(HESTIA_PLUNIT_FILES ${HESTIA_PLUNIT_FILES} PARENT_SCOPE)
