#!/usr/bin/env bash
# Sets everything up (apt packages, workspace build with tests) and runs every test of the
# package: gtest on the core, simulator, scorer and parameters; rostest on the nodelet; the bag
# tool on a short simulated landing. Ends with the line "N passed, N failed".
set -uo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
export BEACON_LANDING_WS=${BEACON_LANDING_WS:-$repo/.ws}
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
"$repo/scripts/setup.sh" --with-tests || { echo "0 passed, 1 failed"; exit 1; }
ws=$BEACON_LANDING_WS
# setup.bash reads unset variables; Debian's python must stay first on PATH (ROS_ON_DEBIAN, trap 1).
set +u
# shellcheck disable=SC1091
. "$ws/devel/setup.bash"
set -u
export PATH=/usr/bin:/bin:$PATH
results=$ws/build/test_results/beacon_landing
rm -rf "$results"
cd "$ws" && catkin_make run_tests_beacon_landing -j1 > "$ws/test.log" 2>&1
grep -E "^\[ *(RUN|OK|FAILED|PASSED) *\]|FAILURE|Failure|rostest" "$ws/test.log" | grep -vE "^\[ +RUN" | tail -n 80
/usr/bin/python3 "$repo/scripts/count_test_results.py" "$results"
