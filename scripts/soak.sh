#!/usr/bin/env bash
# Soak test (issue 6): the nodelet (launch/landing_estimator.launch, in its manager) on a looping
# simulated bag for N minutes. Samples the manager's resident memory every few seconds and, at
# the end, prints the memory curve and every log line other than the expected time-jump resets
# (scripts/soak_report.py). Passes when RSS grows by less than 1 MB after the first loop and
# nothing unexpected was logged.
#
# Usage: scripts/soak.sh [--minutes 30] [--interval 5]
# Environment: BEACON_LANDING_WS (built workspace, default <repo>/.ws; built by setup.sh when
#   missing), SOAK_MASTER_PORT (default 11393), SOAK_DIR (default a fresh mktemp dir).
set -uo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
minutes=30
interval=5
while (($#)); do
  case "$1" in
    --minutes) minutes=$2; shift 2 ;;
    --interval) interval=$2; shift 2 ;;
    *) echo "usage: $0 [--minutes N] [--interval S]" >&2; exit 2 ;;
  esac
done
ws=${BEACON_LANDING_WS:-$repo/.ws}
if [ ! -x "$ws/devel/lib/beacon_landing/landing_sim_bag" ]; then
  BEACON_LANDING_WS=$ws "$repo/scripts/setup.sh" || exit 1
fi
set +u
# shellcheck disable=SC1091
. "$ws/devel/setup.bash"
set -u
export PATH=/usr/bin:/bin:$PATH
dir=${SOAK_DIR:-$(mktemp -d "${TMPDIR:-/tmp}/beacon_landing_soak.XXXXXX")}
mkdir -p "$dir"
export ROS_MASTER_URI=http://127.0.0.1:${SOAK_MASTER_PORT:-11393}
export ROS_LOG_DIR=$dir/ros_log
unset ROS_IP
export ROS_HOSTNAME=127.0.0.1

pids=()
cleanup() {
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    kill -INT "${pids[i]}" 2>/dev/null
  done
  sleep 3
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done
  wait 2>/dev/null
}
trap cleanup EXIT
trap "exit 130" INT TERM

echo "soak: generating the bag (ci_short, seed 1) in $dir"
"$ws/devel/lib/beacon_landing/landing_sim_bag" --scenario "$repo/config/scenarios/ci_short.yaml" --seed 1 \
  --output "$dir/soak.bag" --estimator-params "$dir/params.yaml" > "$dir/sim.log" 2>&1 ||
  { cat "$dir/sim.log"; echo "soak: landing_sim_bag failed"; exit 1; }
bag_s=$(/usr/bin/python3 -c "import rosbag,sys; b=rosbag.Bag(sys.argv[1]); print(b.get_end_time()-b.get_start_time())" "$dir/soak.bag")
echo "soak: bag lasts ${bag_s} s; running for ${minutes} min, master $ROS_MASTER_URI"

roscore -p "${ROS_MASTER_URI##*:}" > "$dir/roscore.log" 2>&1 &
pids+=($!)
for _ in $(seq 50); do rosparam list >/dev/null 2>&1 && break; sleep 0.2; done
rosparam set /use_sim_time true
roslaunch beacon_landing landing_estimator.launch params:="$dir/params.yaml" > "$dir/launch.log" 2>&1 &
pids+=($!)
manager=""
for _ in $(seq 100); do
  manager=$(pgrep -f "__name:=landing_manager" | head -n 1)
  [ -n "$manager" ] && grep -q "Loading nodelet /landing_estimator\|landing_estimator" "$dir/launch.log" && break
  sleep 0.2
done
[ -n "$manager" ] || { cat "$dir/launch.log"; echo "soak: no nodelet manager"; exit 1; }
sleep 3
# -d 2: the bag's /tf_static is not latched and is played first; without a pause after
# advertising it would be lost to the connection race on the first loop.
rosbag play --clock -l -q -d 2 "$dir/soak.bag" > "$dir/play.log" 2>&1 &
pids+=($!)
# The status of every frame and the IMU as they arrived: a degraded frame in the log can then be
# told apart (the estimator's state there, how late the IMU was).
rosbag record -q -O "$dir/status.bag" /landing_estimator/status /imu/data __name:=soak_recorder \
  > "$dir/record.log" 2>&1 &
pids+=($!)
play_start=$(date +%s.%N)
echo "t_s,rss_kb" > "$dir/rss.csv"
end=$(( $(date +%s) + $(awk -v m="$minutes" 'BEGIN { printf "%d", m * 60 }') ))
while [ "$(date +%s)" -lt "$end" ]; do
  if ! kill -0 "$manager" 2>/dev/null; then echo "soak: the manager died"; break; fi
  rss=$(awk '/^VmRSS:/ { print $2 }' "/proc/$manager/status")
  echo "$(awk -v a="$(date +%s.%N)" -v b="$play_start" 'BEGIN { printf "%.1f", a - b }'),$rss" >> "$dir/rss.csv"
  sleep "$interval"
done
alive=1
kill -0 "$manager" 2>/dev/null || alive=0
# Frames processed: the nodelet's status topic, sampled once before stopping.
timeout 5 rostopic echo -n 1 /landing_estimator/status > "$dir/status_last.txt" 2>&1
cleanup
trap - EXIT
/usr/bin/python3 "$repo/scripts/soak_report.py" --rss "$dir/rss.csv" --log "$dir/launch.log" \
  --bag-seconds "$bag_s" --manager-alive "$alive" --ros-log-dir "$dir/ros_log" --status-bag "$dir/status.bag"
