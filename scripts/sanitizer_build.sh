# shellcheck shell=bash
# Sourced by scripts/run_sanitizers.sh and scripts/run_fuzz.sh: the one ASan + UBSan build both
# use, in its own catkin workspace (the sanitized test suite and the libFuzzer harnesses link the
# same instrumented libraries, so CI compiles them once).
#
# The build: clang-14 (it builds the ROS layer with ASan about 2.5x faster than gcc), no debug
# info unless BEACON_LANDING_SANITIZER_DEBUG_INFO=1 (20 % less to compile; reports still name
# the functions), the shared ASan runtime (the nodelet manager, not instrumented, loads our
# instrumented plugin), everything at -O0 (with UBSan three times faster to compile than -O1)
# but the code where the tests spend their time at -O1 (cmake/tests.cmake:
# BEACON_LANDING_SANITIZER_HOT_FLAGS), and the core and ROS libraries with libFuzzer's coverage
# instrumentation for the harnesses (cmake/tests.cmake: BEACON_LANDING_FUZZ_HARNESSES).
#
# Provides: sanitizer_ws, libasan, build_sanitized TARGET..., san_env REPORT_DIR COMMAND...
# Environment: BEACON_LANDING_SANITIZER_WS (default ${BEACON_LANDING_WS:-<repo>/.ws}-asan).
# Expects: repo (the repository root).

sanitizer_ws=${BEACON_LANDING_SANITIZER_WS:-${BEACON_LANDING_WS:-$repo/.ws}-asan}

if ! command -v clang++-14 >/dev/null || ! [ -e /usr/lib/llvm-14/lib/clang/14.0.6/lib/linux/libclang_rt.fuzzer-x86_64.a ]; then
  echo "sanitizer build: installing clang-14 and libclang-rt-14-dev"
  sudo_cmd=""; [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq clang-14 libclang-rt-14-dev >/dev/null ||
    { echo "sanitizer build: no clang-14"; return 1; }
fi
sanitizer_runtime_dir=$(clang++-14 -print-runtime-dir)
libasan=$sanitizer_runtime_dir/libclang_rt.asan-x86_64.so
[ -e "$libasan" ] || { echo "sanitizer build: no $libasan (libclang-rt-14-dev)"; return 1; }
sanitizer_debug=-g0
[ "${BEACON_LANDING_SANITIZER_DEBUG_INFO:-0}" = 1 ] && sanitizer_debug=-g1
sanitizer_compile_flags="-fsanitize=address,undefined -fno-omit-frame-pointer"
sanitizer_link_flags="-fsanitize=address,undefined -shared-libasan -Wl,-rpath,$sanitizer_runtime_dir"

# build_sanitized TARGET...: builds the targets in $sanitizer_ws (log: $sanitizer_ws/build.log).
build_sanitized() {
  mkdir -p "$sanitizer_ws/src"
  ln -sfn "$repo" "$sanitizer_ws/src/beacon_landing"
  local launcher=()
  command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  (cd "$sanitizer_ws" && catkin_make -j2 "$@" -DCMAKE_BUILD_TYPE=Sanitize "${launcher[@]}" \
    -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
    -DCMAKE_CXX_FLAGS_SANITIZE="-O0 $sanitizer_debug" -DCMAKE_C_FLAGS_SANITIZE="-O0 $sanitizer_debug" \
    -DBEACON_LANDING_SANITIZER_HOT_FLAGS=-O1 -DBEACON_LANDING_FUZZ_HARNESSES=ON \
    -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 \
    -DCMAKE_CXX_FLAGS="$sanitizer_compile_flags" -DCMAKE_C_FLAGS="$sanitizer_compile_flags" \
    -DCMAKE_EXE_LINKER_FLAGS="$sanitizer_link_flags" -DCMAKE_SHARED_LINKER_FLAGS="$sanitizer_link_flags" \
    -DCMAKE_MODULE_LINKER_FLAGS="$sanitizer_link_flags" > "$sanitizer_ws/build.log" 2>&1) ||
    { tail -n 60 "$sanitizer_ws/build.log"; echo "sanitizer build: failed (log $sanitizer_ws/build.log)"; return 1; }
}

# san_env REPORT_DIR COMMAND...: runs COMMAND with the sanitizers' options, reports written to
# REPORT_DIR/report.<exe>.<pid>. Our executables carry the ASan runtime; the one process that is not
# ours but loads our instrumented code, the nodelet manager, gets it preloaded through the test
# launch files' launch_prefix (BEACON_LANDING_TEST_LAUNCH_PREFIX). Preloading it everywhere would
# also put rostest, roslaunch, rosmaster and make under ASan: 11 s -> 35 s a rostest, leak checks
# of the python heaps at exit most of it.
# Leak reports exit 0 (a process must not fail on its own leaks; the reports are judged from the
# files); ASan/UBSan errors abort the process that hit them.
san_env() {
  env BEACON_LANDING_TEST_LAUNCH_PREFIX="env LD_PRELOAD=$libasan" \
    ASAN_OPTIONS="detect_leaks=1:log_path=$1/report:log_exe_name=1:halt_on_error=1:detect_odr_violation=0" \
    LSAN_OPTIONS="suppressions=$repo/test/fuzz/lsan.supp:exitcode=0:print_suppressions=0" \
    UBSAN_OPTIONS="suppressions=$repo/test/fuzz/ubsan.supp:halt_on_error=1:print_stacktrace=1:log_path=$1/report:log_exe_name=1" \
    "${@:2}"
}
