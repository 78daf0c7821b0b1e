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
/usr/bin/python3 - "$results" <<'PY'
import glob, os, sys, xml.etree.ElementTree as ET
tests = failed = 0
paths = sorted(glob.glob(sys.argv[1] + "/**/*.xml", recursive=True))
# rostest writes its summary (rostest-test_ros_X.xml) and the test node's own cases
# (rosunit-X.xml); count the cases once, and the summary only if the node left no cases.
names = {os.path.basename(p) for p in paths}
def counted(path):
    base = os.path.basename(path)
    if base.startswith("rostest-test_ros_"):
        return "rosunit-" + base[len("rostest-test_ros_"):] not in names
    return True
for path in filter(counted, paths):
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError:
        print(f"unreadable result file {path}"); failed += 1; continue
    suites = [root] if root.tag == "testsuite" else root.findall("testsuite")
    for s in suites:
        n = int(s.get("tests", 0)); f = int(s.get("failures", 0)) + int(s.get("errors", 0))
        tests += n; failed += f
        if f: print(f"FAILED in {path}: {f} of {n}")
if tests == 0:
    print("no test results found"); failed += 1
print(f"{tests - min(failed, tests)} passed, {failed} failed")
sys.exit(1 if failed else 0)
PY
