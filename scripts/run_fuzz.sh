#!/usr/bin/env bash
# Builds the libFuzzer harnesses of test/fuzz/ with clang++-14 (ASan + UBSan + libFuzzer, no
# catkin) and runs each for N minutes. Prints executions and time per harness; exits non-zero
# when a harness crashed (the reproducer is kept under the artifact directory it names).
#
# Usage: scripts/run_fuzz.sh [--minutes N] [--only NAME] [--build-only]
#        scripts/run_fuzz.sh --reproduce NAME FILE   (runs one input once, with the stack)
# Environment: BEACON_LANDING_FUZZ_DIR (default <repo>/.fuzz: objects, binaries, corpora,
#   crash artifacts; .fuzz/ is gitignored), BEACON_LANDING_FUZZ_WS (catkin workspace whose
#   devel/include holds the generated message headers; built here when missing).
set -uo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH   # Debian's python first (ROS_ON_DEBIAN, trap 1)
minutes=1
only=""
build_only=0
reproduce=()
while (($#)); do
  case "$1" in
    --minutes) minutes=$2; shift 2 ;;
    --only) only=$2; shift 2 ;;
    --build-only) build_only=1; shift ;;
    --reproduce) reproduce=("$2" "$3"); shift 3 ;;
    *) echo "usage: $0 [--minutes N] [--only NAME] [--build-only] | --reproduce NAME FILE" >&2; exit 2 ;;
  esac
done
out=${BEACON_LANDING_FUZZ_DIR:-$repo/.fuzz}
ws=${BEACON_LANDING_FUZZ_WS:-${TMPDIR:-/tmp}/beacon_landing_ws_fuzz}
cxx=clang++-14
# ccache, when installed, makes a second build (CI on the same machine) mostly cache hits.
compile=$cxx
command -v ccache >/dev/null && compile="ccache $cxx"
harnesses=(fuzz_detector fuzz_adapters fuzz_pipeline)

command -v "$cxx" >/dev/null && [ -e /usr/lib/llvm-14/lib/clang/14.0.6/lib/linux/libclang_rt.fuzzer-x86_64.a ] || {
  echo "run_fuzz: installing clang-14 and libclang-rt-14-dev"
  sudo_cmd=""; [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get install -y -qq clang-14 libclang-rt-14-dev >/dev/null || { echo "run_fuzz: no clang-14"; exit 1; }
}

# Generated message headers (the ROS layer includes beacon_landing/*.h): one catkin target.
if [ ! -d "$ws/devel/include/beacon_landing" ]; then
  echo "run_fuzz: generating message headers in $ws"
  mkdir -p "$ws/src" && ln -sfn "$repo" "$ws/src/beacon_landing"
  (cd "$ws" && catkin_make -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 \
      -DPython3_EXECUTABLE=/usr/bin/python3 -j2 beacon_landing_generate_messages_cpp >"$ws/gen.log" 2>&1) ||
    { tail -n 30 "$ws/gen.log"; echo "run_fuzz: message generation failed"; exit 1; }
fi

mkdir -p "$out/obj" "$out/bin"
flags=(-std=c++17 -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all
  -I"$repo/include" -I"$repo/test/fuzz" -isystem "$ws/devel/include" -isystem /usr/include/eigen3
  -isystem /usr/include/opencv4 -DBEACON_LANDING_FUZZ)
# The whole core (every file of cmake/core.cmake's library) plus what the harnesses drive.
sources=()
for source in "$repo"/src/core/*.cpp; do sources+=("src/core/$(basename "$source")"); done
sources+=(src/ros/message_adapters.cpp src/ros/estimator_pipeline.cpp test/ros/synthetic_scene.cpp)
libs=(-lroscpp_serialization -lrostime -ltf2 -lconsole_bridge -lopencv_imgproc -lopencv_core -lboost_system)

build_start=$(date +%s)
objects=()
to_build=()
for s in "${sources[@]}"; do
  o="$out/obj/$(echo "$s" | tr / _).o"
  objects+=("$o")
  # Rebuild when the source or any project header is newer than the object.
  if [ ! -e "$o" ] || [ "$repo/$s" -nt "$o" ] ||
     [ -n "$(find "$repo/include" "$repo/test/ros" -newer "$o" -name '*.hpp' -print -quit)" ]; then
    to_build+=("$s")
  fi
done
if ((${#to_build[@]})); then
  echo "run_fuzz: compiling ${#to_build[@]} sources with $cxx (ASan+UBSan, -fsanitize=fuzzer-no-link)"
  printf '%s\n' "${to_build[@]}" | xargs -P 2 -I{} sh -c \
    'out=$0; src=$1; repo=$2; shift 2; o="$out/obj/$(echo "$src" | tr / _).o"; '"$compile"' "$@" -c "$repo/$src" -o "$o" || { rm -f "$o"; exit 255; }' \
    "$out" {} "$repo" "${flags[@]}" -fsanitize=fuzzer-no-link 2>&1 | grep -v "^$" | tail -n 40
  for o in "${objects[@]}"; do [ -e "$o" ] || { echo "run_fuzz: build failed"; exit 1; }; done
fi
for h in "${harnesses[@]}"; do
  [ -n "$only" ] && [ "$only" != "$h" ] && continue
  bin="$out/bin/$h"
  if [ ! -e "$bin" ] || [ -n "$(find "$repo/test/fuzz" "${objects[@]}" -newer "$bin" -print -quit)" ]; then
    "$cxx" "${flags[@]}" -fsanitize=fuzzer "$repo/test/fuzz/$h.cpp" "${objects[@]}" "${libs[@]}" -o "$bin" ||
      { echo "run_fuzz: $h failed to build"; exit 1; }
  fi
done
echo "run_fuzz: build took $(( $(date +%s) - build_start )) s (binaries in $out/bin)"
((build_only)) && exit 0

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
if ((${#reproduce[@]})); then
  exec "$out/bin/${reproduce[0]}" -runs=1 "${reproduce[1]}"
fi

seconds=$(awk -v m="$minutes" 'BEGIN { printf "%d", m * 60 }')
failed=0
summary=()
for h in "${harnesses[@]}"; do
  [ -n "$only" ] && [ "$only" != "$h" ] && continue
  corpus="$out/corpus/$h"
  artifacts="$out/artifacts/$h/"
  mkdir -p "$corpus" "$artifacts"
  log="$out/$h.log"
  echo "run_fuzz: $h for ${seconds} s (corpus $corpus)"
  start=$(date +%s)
  # -fork/-jobs are not used: the machine has 2 cores shared with the build.
  "$out/bin/$h" "$corpus" -max_total_time="$seconds" -timeout=60 -rss_limit_mb=2560 -max_len=8192 \
    -print_final_stats=1 -artifact_prefix="$artifacts" >"$log" 2>&1
  rc=$?
  elapsed=$(( $(date +%s) - start ))
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -n 1)
  [ -n "$execs" ] || execs=$(grep -oE '^#[0-9]+' "$log" | tail -n 1 | tr -d '#')
  cov=$(grep -oE 'cov: [0-9]+' "$log" | tail -n 1)
  units=$(ls "$corpus" | wc -l)
  if [ $rc -ne 0 ]; then
    failed=1
    crash=$(grep -oE "Test unit written to [^ ]+" "$log" | tail -n 1 | sed 's/Test unit written to //')
    echo "run_fuzz: $h CRASHED (exit $rc) after ${elapsed} s; reproducer: ${crash:-see $log}"
    grep -E "ERROR: |runtime error|SUMMARY|^    #[0-9]+ " "$log" | head -n 30
    echo "  reproduce: $0 --reproduce $h ${crash:-FILE}"
    summary+=("$h: CRASH after ${execs:-?} executions in ${elapsed} s")
  else
    summary+=("$h: ${execs:-?} executions in ${elapsed} s, ${cov:-cov: ?} edges, corpus $units inputs")
  fi
done
echo "run_fuzz: summary"
printf '  %s\n' "${summary[@]}"
if ((failed)); then echo "0 passed, 1 failed"; exit 1; fi
echo "${#summary[@]} passed, 0 failed"
