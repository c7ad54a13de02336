#!/usr/bin/env bash
# Quick start, command 2 (and CI's .ci/run): install what is missing, build
# with warnings as errors, and run every test: plunit files, GoogleTest,
# and end-to-end tests of the binary. Then the same tests again in an
# AddressSanitizer + UndefinedBehaviorSanitizer build, but for the studies
# (below).
# Then the server's concurrency tests in a ThreadSanitizer build of only
# what they need (docs/testing.md).
# Last, a smoke run of every fuzz target (15 s each, scripts/fuzz.sh): it
# catches regressions, it is not a campaign (docs/fuzzing.md).
#   HESTIA_SKIP_SANITIZE=1  skip the sanitizer pass (quicker local runs)
#   HESTIA_SKIP_TSAN=1      skip the ThreadSanitizer stage
#   HESTIA_SKIP_FUZZ=1      skip the fuzz smoke run
#
# The next stage's build runs in the background, at nice 19, while a
# stage's tests run: tests wait on servers, sockets and child processes,
# and left the two cores a third idle (CI of 2026-12-24: 65 CPU minutes in
# 51 minutes of wall time). At nice 19 the build takes only what the tests
# leave. Each build is then run again in the foreground: a no-op when the
# background one succeeded, and where a failed one shows its errors.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
jobs=$(nproc)
# Each stage says how long it took, so a CI run over its budget shows where.
stage_start=$SECONDS
stage_done() { echo "test.sh: stage '$1' took $((SECONDS - stage_start)) s (total $SECONDS s)" >&2; stage_start=$SECONDS; }
skip() { [ "${1:-0}" = 1 ]; }

configure_asan() {
  # -g1 (line tables) is all a sanitizer report needs, and compiles faster.
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O0 -g1" \
        -DHESTIA_WERROR=ON -DHESTIA_SANITIZE=ON -DHESTIA_BENCH=OFF >/dev/null
}
build_asan() { cmake --build build-asan -j "$jobs"; }
# ThreadSanitizer sees races inside one process, so its tests are the
# in-process ones: run_server on a thread with many clients, streams and a
# SIGTERM (tests/tsan), the event feed and the limits. Only their targets
# are built (hestia_kb, hestia_app, no PCL/OpenCV/OMPL code).
configure_tsan() {
  cmake -S . -B build-tsan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" \
        -DHESTIA_WERROR=ON -DHESTIA_SANITIZE=thread -DHESTIA_BENCH=OFF >/dev/null
}
build_tsan() {
  cmake --build build-tsan -j "$jobs" --target hestia_rules_state serve_tsan_tests app_event_feed_tests \
        app_serve_limits_tests
}
build_fuzz() { ./scripts/fuzz.sh --build build-fuzz --jobs "$jobs" --build-only; }

# A background build: its output in a log (the foreground rerun shows what
# matters), its pid in bg_pid; bg_wait waits for it, whatever its result.
bg_pid=
bg_start() {
  local log=$1
  shift
  mkdir -p "$(dirname "$log")"
  # A process group of its own (set -m), so that stopping it stops ninja
  # and the compilers under it too; but the same session: with the
  # kernel's autogroup scheduling (on here), nice only ranks processes
  # within a session, and a build in a session of its own (setsid) took
  # half the CPU from the tests whatever its nice.
  set -m
  "$@" >"$log" 2>&1 </dev/null &
  bg_pid=$!
  set +m
}
bg_wait() {
  if [ -n "$bg_pid" ]; then
    wait "$bg_pid" || true
    bg_pid=
  fi
}
trap 'if [ -n "$bg_pid" ]; then kill -- "-$bg_pid" 2>/dev/null || true; fi' EXIT

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHESTIA_WERROR=ON >/dev/null
cmake --build build -j "$jobs"
stage_done build

if ! skip "${HESTIA_SKIP_SANITIZE:-0}"; then
  configure_asan
  bg_start build-asan/background-build.log nice -n 19 bash -c "$(declare -f build_asan); jobs=$jobs; build_asan"
fi
ctest --test-dir build -j "$jobs" --output-on-failure --timeout 300
stage_done test

# The studies: measurements on real data whose work is inside OpenCV, PCL
# and OctoMap (not instrumented), over code paths that smaller tests also
# take in the sanitizer pass: the people studies (framings, cascades,
# features, enrolment jitter, the face net on every ORL image, whole
# frames), the fast-against-baseline zones on all but one mOSD scene and
# the room scans, the ray cache's agreement walks but the Kinect frame.
# They ran in the first pass; here they cost seven minutes (2026-12-24).
studies=(
  'people\.Frames\..*'
  'people\.HouseholdProtocol\.(Resnet(Detected)?(Two|Three|Five|Fifteen)[A-Za-z]*|[A-Za-z]+OnTheDevelopment(People|Draws)|DevelopmentSweep)'
  'people\.Protocol\.(ResnetAsMeasured|DevelopmentSweep)'
  'nav\.OctoMapAgreement\.RayCache(WithoutStopping|MarksWhatPlainInsertionMarksOnAFurnished|UpdatesAMapLoadedFromBt)[A-Za-z]*'
  'perception\.Samples/PclClouds\.[A-Za-z]+/"(person|milk_cartoon_all_small_clorox|capture0001|table_scene_mug_stereo_textured)"'
  'perception\.Learn/Mosd\.[A-Za-z]+/"learn(2|8|14|18|22|27|36|40|44)"'
)
studies_re="^($(IFS='|'; echo "${studies[*]}"))\$"

if ! skip "${HESTIA_SKIP_SANITIZE:-0}"; then
  bg_wait
  build_asan
  stage_done asan-build
  # The next stages' builds, in the background while the sanitizer tests run.
  next=""
  if ! skip "${HESTIA_SKIP_TSAN:-0}"; then configure_tsan; next+="build_tsan; "; fi
  if ! skip "${HESTIA_SKIP_FUZZ:-0}"; then next+="build_fuzz; "; fi
  if [ -n "$next" ]; then
    bg_start build-tsan/background-build.log nice -n 19 bash -c "$(declare -f build_tsan build_fuzz); jobs=$jobs; $next"
  fi
  # SWI-Prolog keeps its atom and clause tables until exit: that is not a
  # leak of ours, so leak detection is off. It also installs its own
  # signal stack in each thread it runs in, which ASan's would fight with
  # when the thread exits ("unable to unmap"): ASan keeps off it. Every
  # other check stays on.
  ASAN_OPTIONS=detect_leaks=0:use_sigaltstack=0:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build-asan -j "$jobs" --output-on-failure --timeout 600 -E "$studies_re"
  stage_done asan-test
fi

if ! skip "${HESTIA_SKIP_TSAN:-0}"; then
  # The suppressions are for libraries built without TSan, each explained
  # in the file; a report anywhere else fails the stage at once.
  bg_wait
  configure_tsan
  build_tsan
  TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/tests/tsan/suppressions.txt" \
    ctest --test-dir build-tsan -j "$jobs" --output-on-failure --timeout 600 \
      -R '^(tsan\.|app\.(EventFeed|ServeLimits)\.)'
  stage_done tsan
fi

if ! skip "${HESTIA_SKIP_FUZZ:-0}"; then
  bg_wait
  ./scripts/fuzz.sh --seconds 15 --build build-fuzz --jobs "$jobs" --parallel "$jobs"
  stage_done fuzz
fi
