#!/usr/bin/env bash
# Quick start, command 2 (and CI's .ci/run): install what is missing, build
# with warnings as errors, and run every test: plunit files, GoogleTest,
# and end-to-end tests of the binary. Then the same tests again in an
# AddressSanitizer + UndefinedBehaviorSanitizer build.
# Then the server's concurrency tests in a ThreadSanitizer build of only
# what they need (docs/testing.md).
# Last, a smoke run of every fuzz target (15 s each, scripts/fuzz.sh): it
# catches regressions, it is not a campaign (docs/fuzzing.md).
#   HESTIA_SKIP_SANITIZE=1  skip the sanitizer pass (quicker local runs)
#   HESTIA_SKIP_TSAN=1      skip the ThreadSanitizer stage
#   HESTIA_SKIP_FUZZ=1      skip the fuzz smoke run
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
jobs=$(nproc)
# Each stage says how long it took, so a CI run over its budget shows where.
stage_start=$SECONDS
stage_done() { echo "test.sh: stage '$1' took $((SECONDS - stage_start)) s (total $SECONDS s)" >&2; stage_start=$SECONDS; }

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHESTIA_WERROR=ON >/dev/null
cmake --build build -j "$jobs"
stage_done build
ctest --test-dir build -j "$jobs" --output-on-failure --timeout 300
stage_done test

if [ "${HESTIA_SKIP_SANITIZE:-0}" != 1 ]; then
  # -g1 (line tables) is all a sanitizer report needs, and compiles faster.
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O0 -g1" \
        -DHESTIA_WERROR=ON -DHESTIA_SANITIZE=ON -DHESTIA_BENCH=OFF >/dev/null
  cmake --build build-asan -j "$jobs"
  stage_done asan-build
  # SWI-Prolog keeps its atom and clause tables until exit: that is not a
  # leak of ours, so leak detection is off. It also installs its own
  # signal stack in each thread it runs in, which ASan's would fight with
  # when the thread exits ("unable to unmap"): ASan keeps off it. Every
  # other check stays on.
  # The people studies on the development people (sweeps over framings,
  # cascades, features and enrolment jitter, 10-40 s each) run in the first pass
  # only: they repeat, through OpenCV (not instrumented), the code paths
  # the other people tests take, and cost two minutes here.
  ASAN_OPTIONS=detect_leaks=0:use_sigaltstack=0:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build-asan -j "$jobs" --output-on-failure --timeout 600 \
      -E '^people\.(Frames\.[A-Za-z]+OnTheDevelopmentPeople|HouseholdProtocol\.([A-Za-z]+OnTheDevelopment(People|Draws)|DevelopmentSweep))$'
  stage_done asan-test
fi

if [ "${HESTIA_SKIP_TSAN:-0}" != 1 ]; then
  # ThreadSanitizer sees races inside one process, so its tests are the
  # in-process ones: run_server on a thread with many clients, streams and
  # a SIGTERM (tests/tsan), the event feed and the limits. Only their
  # targets are built (hestia_kb, hestia_app, no PCL/OpenCV/OMPL code).
  # The suppressions are for libraries built without TSan, each explained
  # in the file; a report anywhere else fails the stage at once.
  cmake -S . -B build-tsan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" \
        -DHESTIA_WERROR=ON -DHESTIA_SANITIZE=thread -DHESTIA_BENCH=OFF >/dev/null
  cmake --build build-tsan -j "$jobs" --target hestia_rules_state serve_tsan_tests app_event_feed_tests \
        app_serve_limits_tests
  TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/tests/tsan/suppressions.txt" \
    ctest --test-dir build-tsan -j "$jobs" --output-on-failure --timeout 600 \
      -R '^(tsan\.|app\.(EventFeed|ServeLimits)\.)'
  stage_done tsan
fi

if [ "${HESTIA_SKIP_FUZZ:-0}" != 1 ]; then
  ./scripts/fuzz.sh --seconds 15 --build build-fuzz --jobs "$jobs" --parallel "$jobs"
  stage_done fuzz
fi
