#!/usr/bin/env bash
# Runs the test suite under AddressSanitizer + UndefinedBehaviorSanitizer (a CI step, .ci/run).
#
# 1. Self-test: test/fuzz/sanitizer_canary.cpp, built with the same compiler and flags, is run
#    with a heap overflow, a signed overflow and a leak (each must leave a report that fails the
#    run), as a process that is not ours (its leak must be ignored) and clean (no report). A run
#    that could not fail on a real report would be worthless, so this runs every time.
# 2. Build: a separate workspace ($BEACON_LANDING_WS-asan, default <repo>/.ws-asan) with clang-14
#    (it builds the ROS layer with ASan about 2.5x faster than gcc), no debug info (20 % less;
#    reports still name the functions), only the `tests` target (what the tests run, not the
#    demo tools), the shared ASan runtime (the nodelet manager, not instrumented, loads our
#    instrumented plugin). Everything at -O0 (with UBSan three times faster to compile than -O1)
#    but the libraries where the tests spend their time, at -O1 (cmake/tests.cmake:
#    BEACON_LANDING_SANITIZER_HOT_FLAGS): the core, simulator, scorer, the tests' scene.
# 3. Tests: every gtest and rostest of the package, two at a time, slowest first.
#
# Left out: test_accuracy_quick and test_centroid_noise, the two measuring tests (three full
# simulated landings; the centroid noise over two 1000 m landings): 10 to 20x slower under the
# sanitizers, minutes each. Their code (simulator, renderer, detector, bag tool) runs under the
# sanitizers in test_bag_eval_ci, test_beacon_landing_sim and test_core; the measurements
# themselves run in the normal build (scripts/run_tests.sh).
#
# Reports: every process of the run has the ASan runtime preloaded (rostest, roslaunch, python
# and the nodelet manager are not instrumented) and writes to $ws/sanitizer/report.<exe>.<pid>.
# scripts/sanitizer_reports.py judges them: ASan and UBSan errors always fail; leaks fail for our
# executables, the nodelet manager and any stack through our libraries; leaks of the tools the
# run starts (python3, make, sh, xargs, ...) are listed, not counted. test/fuzz/lsan.supp and
# test/fuzz/ubsan.supp hold the suppressions, each documented with its reason.
#
# Usage: scripts/run_sanitizers.sh [--debug-info]   (-g1: file and line in the reports)
#   Ends with "N passed, N failed". Environment: BEACON_LANDING_WS, BEACON_LANDING_SANITIZER_JOBS
#   (tests at a time, default 2).
set -uo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH   # Debian's python first (ROS_ON_DEBIAN, trap 1)
debug=-g0
[ "${1:-}" = "--debug-info" ] && debug=-g1
ws=${BEACON_LANDING_WS:-$repo/.ws}-asan
jobs=${BEACON_LANDING_SANITIZER_JOBS:-2}
start=$(date +%s)
fail() { echo "run_sanitizers: $1"; echo "0 passed, 1 failed"; exit 1; }

command -v clang++-14 >/dev/null || {
  echo "run_sanitizers: installing clang-14"
  sudo_cmd=""; [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get install -y -qq clang-14 libclang-rt-14-dev >/dev/null || fail "no clang-14"
}
runtime_dir=$(clang++-14 -print-runtime-dir)
libasan=$runtime_dir/libclang_rt.asan-x86_64.so
[ -e "$libasan" ] || fail "no $libasan (libclang-rt-14-dev)"
san="-fsanitize=address,undefined -fno-omit-frame-pointer"
link="-fsanitize=address,undefined -shared-libasan -Wl,-rpath,$runtime_dir"
mkdir -p "$ws"
reports=$ws/sanitizer
# The tools the run starts must not fail on their own leaks: leak reports exit 0 and are judged
# from the files; ASan/UBSan errors abort the process that hit them.
san_env() {
  env LD_PRELOAD="$libasan" \
    ASAN_OPTIONS="detect_leaks=1:log_path=$1/report:log_exe_name=1:halt_on_error=1:detect_odr_violation=0" \
    LSAN_OPTIONS="suppressions=$repo/test/fuzz/lsan.supp:exitcode=0:print_suppressions=0" \
    UBSAN_OPTIONS="suppressions=$repo/test/fuzz/ubsan.supp:halt_on_error=1:print_stacktrace=1:log_path=$1/report:log_exe_name=1" \
    "${@:2}"
}
judge() { /usr/bin/python3 "$repo/scripts/sanitizer_reports.py" "$@"; }

# 1. Self-test.
canary_dir=$ws/canary
rm -rf "$canary_dir" && mkdir -p "$canary_dir/bin"
# shellcheck disable=SC2086
clang++-14 -std=c++17 -O1 $debug $san $link "$repo/test/fuzz/sanitizer_canary.cpp" -o "$canary_dir/bin/sanitizer_canary" ||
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
mkdir -p "$ws/src"
ln -sfn "$repo" "$ws/src/beacon_landing"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
cd "$ws"
echo "run_sanitizers: building the tests in $ws (clang-14, ASan+UBSan, -O0/-O1 $debug, -j2)"
catkin_make -j2 tests -DCMAKE_BUILD_TYPE=Sanitize "${launcher[@]}" \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DCMAKE_CXX_FLAGS_SANITIZE="-O0 $debug" -DCMAKE_C_FLAGS_SANITIZE="-O0 $debug" \
  -DBEACON_LANDING_SANITIZER_HOT_FLAGS=-O1 \
  -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 \
  -DCMAKE_CXX_FLAGS="$san" -DCMAKE_C_FLAGS="$san" \
  -DCMAKE_EXE_LINKER_FLAGS="$link" -DCMAKE_SHARED_LINKER_FLAGS="$link" \
  -DCMAKE_MODULE_LINKER_FLAGS="$link" > "$ws/build.log" 2>&1 ||
  { tail -n 60 "$ws/build.log"; fail "build failed (log $ws/build.log)"; }
built=$(date +%s)
echo "run_sanitizers: build took $((built - start)) s"

# 3. Tests.
set +u
# shellcheck disable=SC1091
. "$ws/devel/setup.bash"
set -u
export PATH=/usr/bin:/bin:$PATH
rm -rf "$reports" "$ws/build/test_results/beacon_landing" "$ws"/test_run_tests_*.log
mkdir -p "$reports"
export ROS_LOG_DIR=$ws/ros_log
cd "$ws/build"
skipped="test_accuracy_quick|test_centroid_noise"
# Slowest first, so that the last one running is a short one.
slowest="bad_input|exposure_closed_loop|test_core|bag_eval_ci|estimator_outputs|landing_estimator_nodelet|steady_state"
targets=$(make help | grep -oE "run_tests_beacon_landing_(gtest|rostest)_[A-Za-z0-9_.-]+" | sort -u | grep -vE "$skipped")
tests=$( (echo "$targets" | grep -E "$slowest"; echo "$targets" | grep -vE "$slowest") )
echo "run_sanitizers: $(echo "$tests" | wc -l) tests, $jobs at a time (left out: ${skipped//|/, })"
echo "$tests" | san_env "$reports" xargs -P "$jobs" -I{} sh -c 'make {} > "$0/test_{}.log" 2>&1' "$ws"
cat "$ws"/test_run_tests_*.log > "$ws/test.log"
grep -E "^\[ *(RUN|OK|FAILED|PASSED) *\]|FAILURE|Failure|rostest" "$ws/test.log" | grep -vE "^\[ +RUN" | tail -n 40
finished=$(date +%s)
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
