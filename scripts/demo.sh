#!/usr/bin/env bash
# Quick start, command 1: install what is missing, build, and run the main
# job, `hestia demo`: a morning routine in the bundled thesis house
# (medication for Ana, who is in the bedroom; door_one closes while the
# robot is on its way; a hazard in the corridor), as a timeline, a summary
# and a picture of the house with the route, build/demo.png. Then the
# thesis's own examples: the route from the kitchen to the bedroom
# (Execution Result 4.1) and, with door_one closed, the door that blocks
# it (Execution Result 4.7); last a metric plan across the AWS small house,
# drawn to build/plan.png.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
# The same configuration as scripts/test.sh, so that the two share one build.
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHESTIA_WERROR=ON >/dev/null
cmake --build build --target hestia
echo
echo "== hestia demo --png build/demo.png   (examples/scripts/thesis_morning.pl)"
./build/controller/hestia demo --png build/demo.png
echo
echo "== hestia route kitchen bedroom   (thesis Execution Result 4.1)"
./build/controller/hestia route kitchen bedroom
echo
echo "== hestia route living_room kitchen --closed door_one --json   (Execution Result 4.7)"
./build/controller/hestia route living_room kitchen --closed door_one --json || test $? -eq 2
echo
echo "== hestia plan bedroom kitchen --facts examples/aws_small_house/house.pl --attempts 8 --png build/plan.png   (best of 8 plans per segment: fewer detours)"
./build/controller/hestia plan bedroom kitchen --facts examples/aws_small_house/house.pl \
  --state build/demo-state.db --attempts 8 --png build/plan.png
