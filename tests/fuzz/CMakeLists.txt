# Fuzz targets, one per reader of outside input (issue #16, docs/fuzzing.md).
# Each target_<name>.cpp defines hestia_fuzz_one() and is built
#  - always, as replay_<name>: runs every seed and every regression input
#    once (ctest fuzz.replay.<name>), so inputs that once crashed stay in the
#    regular suite, in the normal and the sanitizer builds;
#  - with -DHESTIA_FUZZ=ON (clang), also as fuzz_<name>, a libFuzzer binary;
#    scripts/fuzz.sh runs them (the CI smoke run and campaigns).
set(HESTIA_FUZZ_DIR ${CMAKE_CURRENT_SOURCE_DIR})
add_library(hestia_fuzz_support STATIC fuzz_support.cpp)
target_link_libraries(hestia_fuzz_support PUBLIC hestia::kb PRIVATE hestia_warnings)
target_include_directories(hestia_fuzz_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Where kb_watch.pl is read from (fuzz_engine()).
target_compile_definitions(hestia_fuzz_support PRIVATE HESTIA_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

if(HESTIA_FUZZ)
  add_custom_target(hestia_fuzz)
endif()

# The seed folders of each target, and its dictionary (tests/fuzz/dict).
set(HESTIA_FUZZ_TARGETS "" CACHE INTERNAL "")
function(hestia_fuzz_target name)
  cmake_parse_arguments(F "" "DICT" "LIBS;SEEDS" ${ARGN})
  foreach(kind replay libfuzzer)
    if(kind STREQUAL "libfuzzer" AND NOT HESTIA_FUZZ)
      continue()
    endif()
    set(exe ${kind}_${name})
    if(kind STREQUAL "libfuzzer")
      set(exe fuzz_${name})
    endif()
    add_executable(${exe} target_${name}.cpp main_${kind}.cpp)
    target_link_libraries(${exe} PRIVATE hestia_fuzz_support ${F_LIBS} hestia_warnings)
    if(kind STREQUAL "libfuzzer")
      target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
      add_dependencies(hestia_fuzz ${exe})
    endif()
  endforeach()
  set(dirs ${HESTIA_FUZZ_DIR}/regressions/${name})
  foreach(s ${F_SEEDS})
    list(APPEND dirs ${s})
  endforeach()
  # Replaying the regressions is part of every build's suite. SWI-Prolog
  # keeps its tables until exit (see scripts/test.sh): no leak check here;
  # the fuzzing runs check leaks with tests/fuzz/lsan.supp.
  add_test(NAME fuzz.replay.${name} COMMAND replay_${name} ${dirs})
  set_tests_properties(fuzz.replay.${name} PROPERTIES
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:use_sigaltstack=0:abort_on_error=0")
  # What scripts/fuzz.sh reads: name, binary, dictionary, seed folders.
  string(REPLACE ";" ":" seed_path "${dirs}")
  file(APPEND ${PROJECT_BINARY_DIR}/fuzz-targets.txt.new
       "${name}|${CMAKE_CURRENT_BINARY_DIR}/fuzz_${name}|${HESTIA_FUZZ_DIR}/dict/${F_DICT}|${seed_path}\n")
endfunction()

file(WRITE ${PROJECT_BINARY_DIR}/fuzz-targets.txt.new "")
set(src ${PROJECT_SOURCE_DIR})
hestia_fuzz_target(facts DICT prolog.dict
  SEEDS ${src}/facts ${src}/tests/data/kb ${src}/tests/data/facts/broken ${src}/tests/data/unicode_house
        ${src}/examples/aws_small_house)
hestia_fuzz_target(script DICT prolog.dict SEEDS ${src}/examples/scripts ${src}/tests/data/scripts)
hestia_fuzz_target(house_test DICT prolog.dict SEEDS ${src}/facts/thesis_house.plt ${src}/examples/aws_small_house/house.plt)
hestia_fuzz_target(goal DICT prolog.dict SEEDS ${HESTIA_FUZZ_DIR}/seeds/goal)
hestia_fuzz_target(pcd DICT pcd.dict LIBS hestia::perception::scene hestia::navigation SEEDS ${HESTIA_FUZZ_DIR}/seeds/pcd)
hestia_fuzz_target(map DICT map.dict LIBS hestia::navigation SEEDS ${HESTIA_FUZZ_DIR}/seeds/map)
hestia_fuzz_target(perception_json DICT json.dict LIBS hestia::perception::scene SEEDS ${HESTIA_FUZZ_DIR}/seeds/perception_json)
hestia_fuzz_target(image DICT image.dict LIBS hestia::perception_people SEEDS ${HESTIA_FUZZ_DIR}/seeds/image)
# hestia serve's request handling (controller/app/serve), through the real
# server on a loopback port inside the fuzzing process.
hestia_fuzz_target(http DICT http.dict LIBS hestia_app_heavy_cli hestia_app hestia_test_support SEEDS ${HESTIA_FUZZ_DIR}/seeds/http)
file(COPY_FILE ${PROJECT_BINARY_DIR}/fuzz-targets.txt.new ${PROJECT_BINARY_DIR}/fuzz-targets.txt ONLY_IF_DIFFERENT)
