#!/usr/bin/env bash
# Quick start, command 1: install what is missing, build, and run the main
# job on the bundled default house (the thesis house): the route from the
# kitchen to the bedroom, as text and as JSON, then a metric plan over a
# real occupancy map, drawn to build/plan.png.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
# The same configuration as scripts/test.sh, so that the two share one build.
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHESTIA_WERROR=ON >/dev/null
cmake --build build --target hestia
echo
echo "== hestia route kitchen bedroom   (thesis Execution Result 4.1)"
./build/controller/hestia route kitchen bedroom
echo
echo "== hestia route living_room kitchen --closed door_one --json   (Execution Result 4.7)"
./build/controller/hestia route living_room kitchen --closed door_one --json || test $? -eq 2
echo
echo "== hestia plan bedroom kitchen --facts examples/aws_small_house/house.pl --png build/plan.png"
./build/controller/hestia plan bedroom kitchen --facts examples/aws_small_house/house.pl \
  --state build/demo-state.db --png build/plan.png
