#!/usr/bin/env bash
# Runs the test suite under AddressSanitizer + UndefinedBehaviorSanitizer (a CI step, .ci/run).
#
# 1. Self-test: test/fuzz/sanitizer_canary.cpp, built with the same compiler and flags, is run
#    with a heap overflow, a signed overflow and a leak (each must leave a report that fails the
#    run), as a process that is not ours (its leak must be ignored) and clean (no report). A run
#    that could not fail on a real report would be worthless, so this runs every time.
# 2. Build: scripts/sanitizer_build.sh, in its own workspace ($BEACON_LANDING_WS-asan, default
#    <repo>/.ws-asan; the libFuzzer harnesses of scripts/run_fuzz.sh are built there too), only
#    the `tests` target (what the tests run, not the demo tools).
# 3. Tests: every gtest and rostest of the package, two at a time, slowest first.
#
# Left out: the four measuring tests, test_accuracy_quick (three full simulated landings),
# test_centroid_noise (two 1000 m landings), test_acquisition (two 8 s acquisitions from 1000 m)
# and test_exposure_closed_loop (three 1500 m approaches through the full IR renderer: 11-20 s in Release, over 7 min here under load, not
# finished): 10 to 30x slower under the sanitizers. Their code (simulator, renderer, detector,
# exposure controller, bag tool) runs under the sanitizers in test_bag_eval_ci,
# test_beacon_landing_sim and test_core; the measurements themselves run in the normal build
# (scripts/run_tests.sh, CI's first step).
#
# Reports: every instrumented process of the run writes to $ws/sanitizer/report.<exe>.<pid>: our
# executables, and the nodelet manager (not instrumented), which the test launch files start with
# the ASan runtime preloaded (scripts/sanitizer_build.sh: san_env).
# scripts/sanitizer_reports.py judges them: ASan and UBSan errors always fail; leaks fail for our
# executables, the nodelet manager and any stack through our libraries; leaks of the tools the
# run starts (python3, make, sh, xargs, ...) are listed, not counted. test/fuzz/lsan.supp and
# test/fuzz/ubsan.supp hold the suppressions, each documented with its reason.
#
# Usage: scripts/run_sanitizers.sh [--debug-info] [--build-only]
#   --debug-info: -g1 (file and line in the reports); --build-only: self-test and build, no tests
#   (.ci/run builds while the normal suite runs). Ends with "N passed, N failed".
#   Environment: BEACON_LANDING_WS, BEACON_LANDING_SANITIZER_WS, BEACON_LANDING_SANITIZER_JOBS
#   (tests at a time, default 2).
set -uo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH   # Debian's python first (ROS_ON_DEBIAN, trap 1)
build_only=0
while (($#)); do
  case "$1" in
    --debug-info) export BEACON_LANDING_SANITIZER_DEBUG_INFO=1; shift ;;
    --build-only) build_only=1; shift ;;
    *) echo "usage: $0 [--debug-info] [--build-only]" >&2; exit 2 ;;
  esac
done
jobs=${BEACON_LANDING_SANITIZER_JOBS:-2}
start=$(date +%s)
fail() { echo "run_sanitizers: $1"; echo "0 passed, 1 failed"; exit 1; }
# shellcheck source=scripts/sanitizer_build.sh
. "$repo/scripts/sanitizer_build.sh" || fail "no sanitizer toolchain"
ws=$sanitizer_ws
mkdir -p "$ws"
reports=$ws/sanitizer
judge() { /usr/bin/python3 "$repo/scripts/sanitizer_reports.py" "$@"; }

# 1. Self-test.
canary_dir=$ws/canary
rm -rf "$canary_dir" && mkdir -p "$canary_dir/bin"
# shellcheck disable=SC2086
clang++-14 -std=c++17 -O1 $sanitizer_debug $sanitizer_compile_flags $sanitizer_link_flags "$repo/test/fuzz/sanitizer_canary.cpp" -o "$canary_dir/bin/sanitizer_canary" ||
  fail "self-test: the canary does not build"
cp "$canary_dir/bin/sanitizer_canary" "$canary_dir/bin/foreign_tool"
self_test() {  # <expected: fail|pass> <executable> <fault>
  local dir=$canary_dir/$2.$3
  mkdir -p "$dir"
  san_env "$dir" "$canary_dir/bin/$2" "$3" >/dev/null 2>&1
  if judge "$dir" sanitizer_canary >"$dir.judged" 2>&1; then local verdict=pass; else local verdict=fail; fi
  [ "$verdict" = "$1" ] || { cat "$dir.judged"; fail "self-test: $2 $3 should $1 the run but does not"; }
}
self_test pass sanitizer_canary none
self_test fail sanitizer_canary heap-overflow
self_test fail sanitizer_canary signed-overflow
self_test fail sanitizer_canary leak
self_test pass foreign_tool leak
self_test fail foreign_tool heap-overflow
echo "run_sanitizers: self-test passed (heap overflow, signed overflow and leak reported; a foreign tool's leak ignored)"

# 2. Build.
echo "run_sanitizers: building the tests in $ws (clang-14, ASan+UBSan, -O0/-O1 $sanitizer_debug, -j2)"
build_sanitized tests || fail "build failed"
built=$(date +%s)
echo "run_sanitizers: build took $((built - start)) s"
if ((build_only)); then echo "run_sanitizers: built (--build-only: no tests run)"; exit 0; fi

# 3. Tests.
set +u
# shellcheck disable=SC1091
. "$ws/devel/setup.bash"
set -u
export PATH=/usr/bin:/bin:$PATH
rm -rf "$reports" "$ws/build/test_results/beacon_landing" "$ws"/test_run_tests_*.log
mkdir -p "$reports"
export ROS_LOG_DIR=$ws/ros_log
export BEACON_LANDING_SANITIZED=1   # the rostests allow for frames the slowed node skips
cd "$ws/build" || fail "no $ws/build"
skipped="test_accuracy_quick|test_centroid_noise|test_acquisition|test_exposure_closed_loop"
# Slowest first, so that the last one running is a short one.
slowest="test_bag_eval_ci|test_core|bad_input|estimator_outputs|landing_estimator_nodelet|steady_state"
targets=$(make help | grep -oE "run_tests_beacon_landing_(gtest|rostest)_[A-Za-z0-9_.-]+" | sort -u | grep -vE "$skipped")
tests=$( (echo "$targets" | grep -E "$slowest"; echo "$targets" | grep -vE "$slowest") )
echo "run_sanitizers: $(echo "$tests" | wc -l) tests, $jobs at a time (left out: ${skipped//|/, })"
rm -f "$ws/test_times.txt"
echo "$tests" | san_env "$reports" xargs -P "$jobs" -I{} sh -c \
  's=$(date +%s); make {} > "$0/test_{}.log" 2>&1; echo "$(( $(date +%s) - s )) s {}" >> "$0/test_times.txt"' "$ws"
cat "$ws"/test_run_tests_*.log > "$ws/test.log"
grep -E "^\[ *(RUN|OK|FAILED|PASSED) *\]|FAILURE|Failure|rostest" "$ws/test.log" | grep -vE "^\[ +RUN" | tail -n 40
finished=$(date +%s)
echo "run_sanitizers: wall time per test (slowest first):"
sort -rn "$ws/test_times.txt" | sed 's/run_tests_beacon_landing_//; s/^/  /'
echo "run_sanitizers: tests took $((finished - built)) s, total $((finished - start)) s"

# Ours: the package's executables, and the nodelet manager that runs our plugin.
mapfile -t ours < <(find "$ws/devel/lib/beacon_landing" -maxdepth 1 -type f -executable -printf '%f\n')
judge "$reports" nodelet "${ours[@]}"
sanitizer_failures=$?
/usr/bin/python3 - "$ws/build/test_results/beacon_landing" "$repo/scripts" "$sanitizer_failures" <<'PY'
import sys
sys.path.insert(0, sys.argv[2])
from count_test_results import count, summary
tests, failed = count(sys.argv[1])
failed += int(sys.argv[3])
print(summary(tests, failed))
sys.exit(1 if failed else 0)
PY
