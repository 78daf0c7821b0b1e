#!/usr/bin/env bash
# Builds the workspace with AddressSanitizer + UndefinedBehaviorSanitizer (gcc, -O1 -g1: fast
# to build, still fast enough to run) in a separate workspace ($BEACON_LANDING_WS-asan, default
# <repo>/.ws-asan) and runs the test suite there (gtest, rostest, the bag tool), two tests at a
# time. Fails on a failing test and on any sanitizer report from a beacon_landing process.
#
# Left out under sanitizers: the two measuring tests test_accuracy_quick (three full simulated
# landings, the loose accuracy bars) and test_centroid_noise (the detector's centroid noise over
# two 1000 m landings). Their code (simulator, renderer, detector, bag tool) runs under the
# sanitizers in test_bag_eval_ci, test_beacon_landing_sim and test_core; the measurements
# themselves run in the normal build (scripts/run_tests.sh).
#
# How reports are collected: every process of the test run (rostest, roslaunch and the nodelet
# manager are not instrumented; they load our instrumented libraries) runs with libasan
# preloaded and writes its reports to $ws/sanitizer/<kind>.<exe>.<pid> (log_path). ASan and
# UBSan errors always fail. Leak reports fail for our executables and the nodelet manager
# (which runs our plugin); leaks of python3/cmake/make/sh and other tools started by the run are
# listed but do not fail (they are not our code). test/fuzz/lsan.supp holds suppressions for
# third-party leaks inside our processes, each documented.
#
# Usage: scripts/run_sanitizers.sh       Ends with "N passed, N failed".
# Environment: BEACON_LANDING_WS (the sanitizer workspace is "$BEACON_LANDING_WS-asan"),
#   BEACON_LANDING_SANITIZER_JOBS (tests at a time, default 2).
set -uo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
ws=${BEACON_LANDING_WS:-$repo/.ws}-asan
start=$(date +%s)
mkdir -p "$ws/src"
ln -sfn "$repo" "$ws/src/beacon_landing"
# gcc 12 at -O1 with ASan warns maybe-uninitialized inside libstdc++'s <regex>: not our code.
san="-fsanitize=address,undefined -fno-omit-frame-pointer -Wno-maybe-uninitialized"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cd "$ws"
echo "run_sanitizers: building $ws (ASan+UBSan, -O1 -g1, -j2)"
catkin_make -j2 all tests -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 \
  -DCMAKE_CXX_FLAGS="$san" -DCMAKE_C_FLAGS="$san" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_MODULE_LINKER_FLAGS="-fsanitize=address,undefined" > "$ws/build.log" 2>&1 ||
  { tail -n 60 "$ws/build.log"; echo "run_sanitizers: build failed (log $ws/build.log)"; echo "0 passed, 1 failed"; exit 1; }
built=$(date +%s)
echo "run_sanitizers: build took $((built - start)) s"

set +u
# shellcheck disable=SC1091
. "$ws/devel/setup.bash"
set -u
export PATH=/usr/bin:/bin:$PATH
reports=$ws/sanitizer
rm -rf "$reports" "$ws/build/test_results/beacon_landing" "$ws"/test_run_tests_*.log
mkdir -p "$reports"
export ROS_LOG_DIR=$ws/ros_log
# A master port of our own so that parallel runs on the machine do not meet.
export ROS_MASTER_URI=${ROS_MASTER_URI_ASAN:-http://127.0.0.1:11391}
libasan=$(gcc -print-file-name=libasan.so)
# The test drivers (python, make) must not fail on their own leaks: leak reports exit 0 and are
# judged below from the files; ASan/UBSan errors abort the process that hit them.
san_env=(
  LD_PRELOAD="$libasan"
  ASAN_OPTIONS="detect_leaks=1:log_path=$reports/asan:log_exe_name=1:halt_on_error=1:detect_odr_violation=0"
  LSAN_OPTIONS="suppressions=$repo/test/fuzz/lsan.supp:exitcode=0:print_suppressions=0"
  UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:log_path=$reports/ubsan:log_exe_name=1"
)
# Everything is built above without the preload; make only runs each test's target here.
cd "$ws/build"
skipped="test_accuracy_quick|test_centroid_noise"
tests=$(make help | grep -oE "run_tests_beacon_landing_(gtest|rostest)_[A-Za-z0-9_.-]+" | sort -u | grep -vE "$skipped")
echo "run_sanitizers: $(echo "$tests" | wc -l) tests, ${BEACON_LANDING_SANITIZER_JOBS:-2} at a time (left out: ${skipped//|/, })"
echo "$tests" | env "${san_env[@]}" xargs -P "${BEACON_LANDING_SANITIZER_JOBS:-2}" -I{} \
  sh -c 'make {} > "$0/test_{}.log" 2>&1' "$ws"
cat "$ws"/test_run_tests_*.log > "$ws/test.log"
grep -E "^\[ *(RUN|OK|FAILED|PASSED) *\]|FAILURE|Failure|rostest" "$ws/test.log" | grep -vE "^\[ +RUN" | tail -n 40
finished=$(date +%s)
echo "run_sanitizers: tests took $((finished - built)) s, total $((finished - start)) s"

/usr/bin/python3 - "$ws/build/test_results/beacon_landing" "$reports" "$repo/scripts" <<'PY'
import glob, os, re, sys
sys.path.insert(0, sys.argv[3])
from count_test_results import count, summary
results, reports = sys.argv[1], sys.argv[2]
tests, failed = count(results)
# Sanitizer reports: <kind>.<exe>.<pid>
foreign = re.compile(r"^(python3(\.\d+)?|cmake|make|gmake|sh|bash|dash|rospack|rosversion|catkin_find|"
                     r"ctest|env|sed|grep|cat|ls|uname|ps|rosmaster|rosout)$")
ours_failed = 0
ignored = []
for path in sorted(glob.glob(reports + "/*")):
    base = os.path.basename(path)
    kind, _, rest = base.partition(".")
    exe = rest.rsplit(".", 1)[0]
    text = open(path, errors="replace").read()
    leak_only = "ERROR: LeakSanitizer" in text and "ERROR: AddressSanitizer" not in text and "runtime error" not in text
    if leak_only and foreign.match(exe) and "beacon_landing" not in text:
        ignored.append(exe); continue
    ours_failed += 1
    print(f"SANITIZER REPORT {path}:")
    print("\n".join(text.splitlines()[:40]))
if ignored:
    print(f"ignored leak reports of {len(ignored)} non-project processes: {sorted(set(ignored))}")
print(f"sanitizer reports from project processes: {ours_failed}")
failed += ours_failed
print(summary(tests, failed))
sys.exit(1 if failed else 0)
PY
