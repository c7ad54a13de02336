#!/bin/sh
# What `hestia serve` costs to start (docs/serve.md "Two binaries"): the
# time from exec to the first 200 of GET /api/v1/health, and the resident
# memory once it answers (VmRSS, and of it RssAnon: the process's own pages,
# not the shared libraries' file pages), over N runs (default 7), median and max.
# Usage: bench/serve_start_cost.sh [HESTIA_BINARY] [N] [SERVE OPTION]...
# (default build/controller/hestia, 7; e.g. `... hestia 7 --heavy-routes off`)
set -eu
bin=${1:-build/controller/hestia}
n=${2:-7}
[ $# -ge 2 ] && shift 2 || shift $#
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
times=""
rss=""
anon=""
i=0
while [ "$i" -lt "$n" ]; do
  i=$((i + 1))
  port=$((20000 + ($$ + i) % 20000))
  start=$(date +%s%N)
  XDG_DATA_HOME=$tmp/xdg "$bin" serve --listen 127.0.0.1:$port --state "$tmp/s$i.db" --controller off "$@" 2>"$tmp/err" &
  pid=$!
  until curl -sf "http://127.0.0.1:$port/api/v1/health" >/dev/null 2>&1; do
    kill -0 "$pid" 2>/dev/null || { cat "$tmp/err"; exit 1; }
    sleep 0.005
  done
  end=$(date +%s%N)
  times="$times $(( (end - start) / 1000000 ))"
  rss="$rss $(awk '/VmRSS/ {print $2}' /proc/$pid/status)"
  anon="$anon $(awk '/RssAnon/ {print $2}' /proc/$pid/status)"
  kill -TERM "$pid"
  wait "$pid" || true
done
stats() { printf '%s\n' $1 | sort -n | awk '{a[NR]=$1} END {printf "median %s, max %s", a[int((NR+1)/2)], a[NR]}'; }
echo "start to first health answer (ms): $(stats "$times")   [$times ]"
echo "VmRSS after start (KiB):           $(stats "$rss")   [$rss ]"
echo "RssAnon after start (KiB):         $(stats "$anon")   [$anon ]"
