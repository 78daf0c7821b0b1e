#!/usr/bin/env bash
# Builds the libFuzzer harnesses of test/fuzz/ (ASan + UBSan + libFuzzer, clang-14) in the
# sanitizer build of scripts/sanitizer_build.sh (the core and ROS libraries the sanitized test
# suite runs, compiled once for both) and runs each for N minutes, up to --jobs of them at once
# (default: one per core). Prints executions and time per harness; exits non-zero when a harness
# crashed (the reproducer is kept under the artifact directory it names).
#
# Usage: scripts/run_fuzz.sh [--minutes N] [--jobs N] [--only NAME] [--build-only]
#        scripts/run_fuzz.sh --reproduce NAME FILE   (runs one input once, with the stack;
#        BEACON_LANDING_SANITIZER_DEBUG_INFO=1 rebuilds with file and line in it)
# Environment: BEACON_LANDING_FUZZ_DIR (default <repo>/.fuzz: corpora and crash artifacts;
#   .fuzz/ is gitignored), BEACON_LANDING_WS / BEACON_LANDING_SANITIZER_WS (the sanitizer
#   workspace, default <repo>/.ws-asan).
set -uo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH   # Debian's python first (ROS_ON_DEBIAN, trap 1)
minutes=1
jobs=$(nproc)
only=""
build_only=0
reproduce=()
while (($#)); do
  case "$1" in
    --minutes) minutes=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --only) only=$2; shift 2 ;;
    --build-only) build_only=1; shift ;;
    --reproduce) reproduce=("$2" "$3"); shift 3 ;;
    *) echo "usage: $0 [--minutes N] [--jobs N] [--only NAME] [--build-only] | --reproduce NAME FILE" >&2; exit 2 ;;
  esac
done
[[ $jobs =~ ^[1-9][0-9]*$ ]] || { echo "run_fuzz: --jobs must be a positive integer, not '$jobs'" >&2; exit 2; }
out=${BEACON_LANDING_FUZZ_DIR:-$repo/.fuzz}
harnesses=(fuzz_detector fuzz_adapters fuzz_pipeline)
# shellcheck source=scripts/sanitizer_build.sh
. "$repo/scripts/sanitizer_build.sh" || exit 1

build_start=$(date +%s)
echo "run_fuzz: building the harnesses in $sanitizer_ws"
build_sanitized fuzz_harnesses || exit 1
bin=$sanitizer_ws/devel/lib/beacon_landing
echo "run_fuzz: build took $(( $(date +%s) - build_start )) s (binaries in $bin)"
((build_only)) && exit 0

# The harnesses use the shared ASan runtime, which must be loaded first (LD_PRELOAD, per harness).
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0:detect_odr_violation=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
if ((${#reproduce[@]})); then
  LD_PRELOAD=$libasan exec "$bin/${reproduce[0]}" -runs=1 "${reproduce[1]}"
fi

seconds=$(awk -v m="$minutes" 'BEGIN { printf "%d", m * 60 }')
results=$(mktemp -d)
trap 'rm -rf "$results"' EXIT
# run_harness NAME: fuzzes NAME for $seconds s; prints its outcome and leaves its summary line in
# $results/NAME.ok or $results/NAME.crash.
run_harness() {
  local h=$1 corpus="$out/corpus/$1" artifacts="$out/artifacts/$1/" log="$out/$1.log"
  mkdir -p "$corpus" "$artifacts"
  echo "run_fuzz: $h for ${seconds} s (corpus $corpus)"
  local start rc elapsed execs cov units crash
  start=$(date +%s)
  # One process per harness (no -fork/-jobs): --jobs sets how many harnesses share the cores.
  LD_PRELOAD=$libasan "$bin/$h" "$corpus" -max_total_time="$seconds" -timeout=60 -rss_limit_mb=2560 -max_len=8192 \
    -print_final_stats=1 -artifact_prefix="$artifacts" >"$log" 2>&1
  rc=$?
  elapsed=$(( $(date +%s) - start ))
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -n 1)
  [ -n "$execs" ] || execs=$(grep -oE '^#[0-9]+' "$log" | tail -n 1 | tr -d '#')
  cov=$(grep -oE 'cov: [0-9]+' "$log" | tail -n 1)
  units=$(ls "$corpus" | wc -l)
  if [ $rc -ne 0 ]; then
    crash=$(grep -oE "Test unit written to [^ ]+" "$log" | tail -n 1 | sed 's/Test unit written to //')
    { echo "run_fuzz: $h CRASHED (exit $rc) after ${elapsed} s; reproducer: ${crash:-see $log}"
      grep -E "ERROR: |runtime error|SUMMARY|^    #[0-9]+ " "$log" | head -n 30
      echo "  reproduce: $0 --reproduce $h ${crash:-FILE}"; }
    echo "$h: CRASH after ${execs:-?} executions in ${elapsed} s" > "$results/$h.crash"
  else
    echo "$h: ${execs:-?} executions in ${elapsed} s, ${cov:-cov: ?} edges, corpus $units inputs" > "$results/$h.ok"
  fi
}
running=0
for h in "${harnesses[@]}"; do
  [ -n "$only" ] && [ "$only" != "$h" ] && continue
  if ((running >= jobs)); then wait -n; running=$((running - 1)); fi
  run_harness "$h" &
  running=$((running + 1))
done
wait
echo "run_fuzz: summary"
shopt -s nullglob
ok=("$results"/*.ok)
crashed=("$results"/*.crash)
for f in "${ok[@]}" "${crashed[@]}"; do sed 's/^/  /' "$f"; done
if ((${#crashed[@]})); then echo "${#ok[@]} passed, ${#crashed[@]} failed"; exit 1; fi
echo "${#ok[@]} passed, 0 failed"
