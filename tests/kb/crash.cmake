# The state store's crash test: state_crash_child writes door changes and
# acknowledges each one on stdout; state_crash_test.cpp (in kb_tests)
# SIGKILLs it at random points and checks that every acknowledged change
# survived. Include this file from tests/kb/CMakeLists.txt after kb_tests
# is defined. tests/kb/state_stress.sh runs many more kill points.
add_executable(state_crash_child ${CMAKE_CURRENT_LIST_DIR}/state_crash_child.cpp)
target_link_libraries(state_crash_child PRIVATE hestia::kb hestia_warnings)

if(TARGET kb_tests)
  find_package(SQLite3 REQUIRED)
  target_link_libraries(kb_tests PRIVATE SQLite::SQLite3)
  target_compile_definitions(kb_tests PRIVATE HESTIA_CRASH_CHILD="$<TARGET_FILE:state_crash_child>")
  add_dependencies(kb_tests state_crash_child)
endif()
