#!/bin/sh
# Stress the state store's crash safety: run the StateCrash gtests (see
# state_crash_test.cpp) many times, each time with a new seed and many kill
# points, and stop at the first failure, keeping its files.
#
# Usage: tests/kb/state_stress.sh [BUILD_DIR] [ITERATIONS]
#   BUILD_DIR   a build folder configured with tests/kb/crash.cmake included
#               (default: build); needs its kb_tests and state_crash_child
#   ITERATIONS  how many runs of the crash tests (default: 50)
# Environment:
#   ROUNDS      kill points per run of the single-writer test (default: 10)
#   N           changes each child is asked for (default: 1000, >= 400)
#   SEED        first seed (default: from the clock); run i uses SEED + i
# Example: tests/kb/state_stress.sh build-state 200
#   (about 200 x (10 + 1) kills; a few minutes on a local disk)
# A failure prints the seed; rerun just that one with
#   HESTIA_CRASH_SEED=<seed> HESTIA_CRASH_ROUNDS=<ROUNDS> BUILD_DIR/tests/kb/kb_tests --gtest_filter='StateCrash.*'
set -eu

build=${1:-build}
iterations=${2:-50}
rounds=${ROUNDS:-10}
n=${N:-1000}
seed=${SEED:-$(date +%s)}
tests="$build/tests/kb/kb_tests"

if [ ! -x "$tests" ]; then
  echo "state_stress.sh: $tests not found: build kb_tests in $build first" >&2
  exit 2
fi
if "$tests" --gtest_filter='StateCrash.*' --gtest_list_tests | grep -q TwoKilledWritersOnOneFile; then :; else
  echo "state_stress.sh: $tests has no crash child: include tests/kb/crash.cmake and rebuild" >&2
  exit 2
fi

i=0
start=$(date +%s)
while [ "$i" -lt "$iterations" ]; do
  s=$((seed + i))
  if ! out=$(HESTIA_CRASH_SEED=$s HESTIA_CRASH_ROUNDS=$rounds HESTIA_CRASH_N=$n HESTIA_CRASH_KEEP=1 \
      "$tests" --gtest_filter='StateCrash.*' --gtest_brief=1 2>&1); then
    printf '%s\n' "$out"
    echo "state_stress.sh: FAILED at iteration $i, seed $s (files kept, see above); rerun with"
    echo "  HESTIA_CRASH_SEED=$s HESTIA_CRASH_ROUNDS=$rounds HESTIA_CRASH_N=$n $tests --gtest_filter='StateCrash.*'"
    exit 1
  fi
  i=$((i + 1))
  printf '\rstate_stress.sh: %d/%d runs passed (%d kill points)' "$i" "$iterations" $((i * (rounds + 1)))
done
echo
echo "state_stress.sh: all $iterations runs passed in $(( $(date +%s) - start )) s (seeds $seed..$((seed + iterations - 1)))"
