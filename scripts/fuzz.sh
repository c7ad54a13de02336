#!/usr/bin/env bash
# Runs the libFuzzer targets of tests/fuzz (docs/fuzzing.md).
#   scripts/fuzz.sh [--seconds N] [--runs N] [--build DIR] [--jobs J] [--parallel P] [--lanes L] [--no-leaks] [TARGET...]
# With no TARGET, every target. Each starts from its corpus in
# DIR/fuzz-corpus/TARGET (kept between runs) plus its seeds, with its
# dictionary, leak detection on (tests/fuzz/lsan.supp), a 1 s hang limit (the
# watchdog of tests/fuzz/main_libfuzzer.cpp; HESTIA_FUZZ_HANG_S) and
# a 2 GiB memory limit. A crash, hang, leak or sanitizer report is written to
# DIR/fuzz-findings/TARGET/ and makes the script exit 1 (after the other
# targets have run). The table at the end gives executions, executions per
# second (of wall time, and of the fuzzer's CPU time, which does not vary
# with the machine's load) and coverage (libFuzzer's cov: edges, ft:
# features) per target.
# --no-leaks: no leak detection while fuzzing (a campaign's speed: a Prolog
# input that creates an atom costs a second run and a heap scan otherwise);
# then replay the grown corpus with leaks on: `--runs 0` runs every input
# of the corpus once, leak detection included (docs/fuzzing.md).
# --parallel P: P targets at a time (default 1), each on a core of its own.
# --lanes L: L fuzzer processes per target on its one corpus (libFuzzer
# reloads the corpus every second, so each lane picks up what the others
# found); for a target that mostly waits, such as http on its server, and
# for a campaign on every core. Executions and CPU time are summed over the
# lanes, --runs is per lane, and logs are NAME.log (lane 1), NAME.2.log...
# --build-only: configure and build the targets, run nothing.
# --runs N alone: N inputs, with no time limit; with --seconds, whichever
# ends first.
# Defaults: 15 s per target (CI's smoke run), DIR=build-fuzz, configured and
# built first if needed (clang, -DHESTIA_FUZZ=ON).
set -uo pipefail
cd "$(dirname "$0")/.."
seconds= runs=-1 build=build-fuzz jobs=$(nproc) leaks=1 parallel=1 lanes=1 build_only=0
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --no-leaks) leaks=0; shift ;;
    --parallel) parallel=$2; shift 2 ;;
    --lanes) lanes=$2; shift 2 ;;
    --build-only) build_only=1; shift ;;
    -h|--help) sed -n '2,28p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done

# --runs alone runs that many inputs however long they take; with neither,
# 15 s (CI's smoke run).
if [ -z "$seconds" ]; then
  if [ "$runs" -ge 0 ]; then seconds=0; else seconds=15; fi
fi
if [ ! -f "$build/build.ninja" ]; then
  CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" \
    -DHESTIA_WERROR=ON -DHESTIA_FUZZ=ON -DHESTIA_BENCH=OFF >/dev/null || exit 2
fi
cmake --build "$build" -j "$jobs" --target hestia_fuzz || exit 2
[ "$build_only" = 1 ] && exit 0

list="$build/fuzz-targets.txt"
[ -f "$list" ] || { echo "fuzz.sh: $list is missing; is $build configured with -DHESTIA_FUZZ=ON?" >&2; exit 2; }
if [ ${#targets[@]} -eq 0 ]; then
  mapfile -t targets < <(cut -d'|' -f1 "$list")
fi

# ASan's allocator serves SWI-Prolog's, OpenCV's and PCL's (uninstrumented)
# allocations too: its default fill of every new block (4 KiB of 0xbe), its
# 30-frame allocation stacks and its 256 MiB quarantine (fresh pages, page
# faults) were a tenth of the facts target's CPU time (perf; docs/fuzzing.md).
export ASAN_OPTIONS="detect_leaks=$leaks:use_sigaltstack=0:abort_on_error=0:symbolize=1:max_malloc_fill_size=0:malloc_context_size=10:quarantine_size_mb=64"
export LSAN_OPTIONS="suppressions=$PWD/tests/fuzz/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# One target: its run, then its summary line in $build/fuzz-logs/NAME.row
# and its verdict in NAME.rc (run_one may run in the background).
run_one() {
  local t=$1 line name bin dict seeds corpus findings log start rc took_ns cpu_ms execs cov rate cpu_rate
  line=$(grep "^$t|" "$list")
  IFS='|' read -r name bin dict seeds <<<"$line"
  corpus="$build/fuzz-corpus/$name" findings="$build/fuzz-findings/$name" log="$build/fuzz-logs/$name.log"
  mkdir -p "$corpus" "$findings" "$(dirname "$log")"
  IFS=':' read -ra seed_list <<<"$seeds"
  for s in "${seed_list[@]}"; do
    if [ -d "$s" ]; then find "$s" -maxdepth 1 -type f -exec cp -n {} "$corpus/" \; ; elif [ -f "$s" ]; then cp -n "$s" "$corpus/"; fi
  done
  echo "== $name: $([ "$seconds" = 0 ] && echo "$runs runs" || echo "${seconds} s") from $(ls "$corpus" | wc -l) inputs"
  start=$(date +%s%N)
  # The CPU time too (bash's time: user + system of the fuzzer and its
  # threads): on a shared machine the wall-clock rate varies with the load,
  # executions per CPU second compare across runs.
  TIMEFORMAT='%U %S'
  local lane lane_log pids=() lane_rc
  for lane in $(seq 1 "$lanes"); do
    lane_log=$log
    [ "$lane" -gt 1 ] && lane_log="${log%.log}.$lane.log"
    { time "$bin" "$corpus" -dict="$dict" -max_total_time="$seconds" -runs="$runs" -timeout=0 -rss_limit_mb=2048 \
        -max_len=65536 -detect_leaks=$leaks -artifact_prefix="$findings/" -print_final_stats=1 >"$lane_log" 2>&1 ; } 2>"$lane_log.cpu" &
    pids+=($!)
  done
  rc=0
  for lane in "${pids[@]}"; do
    wait "$lane"; lane_rc=$?
    [ "$lane_rc" -ne 0 ] && rc=$lane_rc
  done
  took_ns=$(( $(date +%s%N) - start ))
  local logs=("$log")
  for lane in $(seq 2 "$lanes"); do logs+=("${log%.log}.$lane.log"); done
  cpu_ms=$(for l in "${logs[@]}"; do cat "$l.cpu"; done | awk '{ s += $1 + $2 } END { printf "%d", s * 1000 }')
  execs=$(for l in "${logs[@]}"; do grep -o 'stat::number_of_executed_units: *[0-9]*' "$l" | grep -o '[0-9]*$' | tail -1; done |
    awk '{ s += $1 } END { if (NR) print s }')
  cov=$(for l in "${logs[@]}"; do grep -oE 'cov: [0-9]+ ft: [0-9]+' "$l" | tail -1; done | sort -t' ' -k2,2n | tail -1)
  rate=$(( ${execs:-0} * 1000000000 / (took_ns > 0 ? took_ns : 1) ))
  cpu_rate=$(( ${execs:-0} * 1000 / (${cpu_ms:-0} > 0 ? ${cpu_ms:-0} : 1) ))
  if [ $rc -ne 0 ]; then
    echo "   $name FOUND something (exit $rc): ${logs[*]}; the input is in $findings/"
    grep -hE "ERROR: |SUMMARY: |broken promise" "${logs[@]}" | head -5 | sed 's/^/   /'
  fi
  printf '%-11s %10s %8s/s %8s/s  %-22s  %s\n' "$name" "${execs:-?}" "$rate" "$cpu_rate" "${cov:-?}" \
    "$([ $rc -eq 0 ] && echo ok || echo FOUND)" >"$build/fuzz-logs/$name.row"
  echo $rc >"$build/fuzz-logs/$name.rc"
}

for t in "${targets[@]}"; do
  grep -q "^$t|" "$list" || { echo "fuzz.sh: no target '$t'; the targets are: $(cut -d'|' -f1 "$list" | tr '\n' ' ')" >&2; exit 2; }
done
mkdir -p "$build/fuzz-logs"
# --parallel N: N targets at a time (one core each; CI's smoke run uses
# every core, a campaign beside other work one).
running=0
for t in "${targets[@]}"; do
  rm -f "$build/fuzz-logs/$t.row" "$build/fuzz-logs/$t.rc"
  run_one "$t" &
  running=$((running + 1))
  if [ "$running" -ge "$parallel" ]; then
    wait -n
    running=$((running - 1))
  fi
done
wait
status=0
summary=()
for t in "${targets[@]}"; do
  rc=$(cat "$build/fuzz-logs/$t.rc" 2>/dev/null || echo 1)
  [ "$rc" = 0 ] || status=1
  summary+=("$(cat "$build/fuzz-logs/$t.row" 2>/dev/null || echo "$t (no result)")")
done
echo
printf '%-11s %10s %10s %10s  %-22s  %s\n' target executions rate 'per CPU s' coverage result
printf '%s\n' "${summary[@]}"
exit $status
