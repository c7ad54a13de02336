# The corpus of broken caretaker facts files (tests/data/facts/broken/), each
# checked by the real `hestia` binary against its .expected diagnostics.
# Included from tests/controller/CMakeLists.txt.
add_executable(facts_corpus_tests ${CMAKE_CURRENT_LIST_DIR}/facts_corpus_test.cpp)
target_link_libraries(facts_corpus_tests PRIVATE GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json hestia_warnings)
target_compile_definitions(facts_corpus_tests PRIVATE
  HESTIA_BIN="$<TARGET_FILE:hestia>"
  HESTIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(facts_corpus_tests hestia)
gtest_discover_tests(facts_corpus_tests TEST_PREFIX "corpus." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
