#!/usr/bin/env bash
# Issue 5's one benchmark command: builds beacon_landing_benchmarks in the workspace of
# scripts/setup.sh ($BEACON_LANDING_WS, default .ws) and runs it on one thread with repetitions,
# then prints the summary table (medians, ratios (3)/(4) and (3)/(5), allocations per frame).
# Usage: scripts/run_benchmarks.sh [extra Google Benchmark flags, e.g. --benchmark_filter=Detector]
#        scripts/run_benchmarks.sh --alloc_trace   (call stacks of the steady state's allocations)
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
ws=${BEACON_LANDING_WS:-$repo/.ws}
export BEACON_LANDING_WS=$ws
# Debian's interpreter first (ROS_ON_DEBIAN, trap 1).
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH

# The peer's library is the benchmark's own dependency; setup.sh installs the rest.
if ! dpkg-query -W -f='${Status}' libapriltag-dev 2>/dev/null | grep -q "install ok installed"; then
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  echo "run_benchmarks: installing libapriltag-dev"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends libapriltag-dev >/dev/null
fi

"$repo/scripts/setup.sh"
# setup.sh configured the workspace (Release); the benchmark is not part of `all`. Configuring
# again finds libapriltag-dev where the workspace was configured before it was installed.
cmake "$ws/build" > "$ws/bench_build.log" 2>&1 ||
  { tail -n 60 "$ws/bench_build.log"; echo "run_benchmarks: configure failed, log in $ws/bench_build.log"; exit 1; }
cmake --build "$ws/build" --target beacon_landing_benchmarks -- -j2 >> "$ws/bench_build.log" 2>&1 ||
  { tail -n 60 "$ws/bench_build.log"; echo "run_benchmarks: build failed, log in $ws/bench_build.log"; exit 1; }
exe=$(find "$ws/devel" "$ws/build" -name beacon_landing_benchmarks -type f -perm -u+x 2>/dev/null | head -n 1)
[ -n "$exe" ] || { echo "run_benchmarks: beacon_landing_benchmarks not built (is libbenchmark-dev installed?)"; exit 1; }

set +u
# shellcheck disable=SC1091
. "$ws/devel/setup.bash"
set -u
echo "run_benchmarks: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'), load: $(cut -d' ' -f1-3 /proc/loadavg)"
if [ "${1:-}" = "--alloc_trace" ]; then
  exec "$exe" --alloc_trace
fi
# One thread: the executable switches OpenCV's pool off; taskset keeps it on one core.
exec taskset -c "${BENCH_CPU:-0}" "$exe" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_color=false "$@"
