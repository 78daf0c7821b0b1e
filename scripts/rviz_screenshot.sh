#!/bin/bash
# Runs the live demo (launch/demo.launch rviz:=true: simulator, estimator, rviz on
# config/landing.rviz) under a virtual X server, waits until the estimator is TRACKING and the
# aircraft has come closer, and writes a screenshot of the whole screen to docs/rviz_demo.png.
#   scripts/rviz_screenshot.sh [--out FILE] [--after-tracking SECONDS]
# Needs the built workspace (BEACON_LANDING_WS, default .ws) and rviz + Xvfb; installs the X
# tools it uses (x11-apps, imagemagick, xdotool) from Debian when they are missing.
set -euo pipefail
REPO=$(cd "$(dirname "$0")/.." && pwd)
WS=${BEACON_LANDING_WS:-$REPO/.ws}
OUT=$REPO/docs/rviz_demo.png
AFTER_TRACKING_S=8
while [ $# -gt 0 ]; do
  case "$1" in
    --out) OUT=$2; shift 2 ;;
    --after-tracking) AFTER_TRACKING_S=$2; shift 2 ;;
    *) echo "usage: $0 [--out FILE] [--after-tracking SECONDS]" >&2; exit 2 ;;
  esac
done

as_root() { if [ "$(id -u)" = 0 ]; then "$@"; else sudo "$@"; fi; }
missing=()
command -v import >/dev/null || missing+=(imagemagick)
command -v xdotool >/dev/null || missing+=(xdotool)
command -v xwd >/dev/null || missing+=(x11-apps)
command -v Xvfb >/dev/null || missing+=(xvfb)
command -v rviz >/dev/null || missing+=(rviz)
if [ ${#missing[@]} -gt 0 ]; then
  as_root apt-get update -qq
  DEBIAN_FRONTEND=noninteractive as_root apt-get install -y -qq "${missing[@]}"
fi

export PATH=/usr/bin:/bin:$PATH
set +u; . "$WS/devel/setup.bash"; set -u
# A private master and display, so that this runs beside other ROS work on the machine.
export ROS_MASTER_URI=http://localhost:${RVIZ_SCREENSHOT_PORT:-11733}
DISPLAY_NUMBER=${RVIZ_SCREENSHOT_DISPLAY:-:97}
WIDTH=1600 HEIGHT=1000

pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap cleanup EXIT

Xvfb "$DISPLAY_NUMBER" -screen 0 ${WIDTH}x${HEIGHT}x24 -nolisten tcp >/dev/null 2>&1 &
pids+=($!)
export DISPLAY=$DISPLAY_NUMBER
sleep 2
LOG=$(mktemp -d)/demo.log
roslaunch beacon_landing demo.launch rviz:=true >"$LOG" 2>&1 &
pids+=($!)

echo "waiting for the estimator to report TRACKING (log: $LOG)"
deadline=$((SECONDS + 120))
until rostopic echo -n 1 /landing_estimator/status/state_name 2>/dev/null | grep -q TRACKING; do
  if [ $SECONDS -gt $deadline ]; then echo "the estimator did not reach TRACKING in 120 s" >&2; exit 1; fi
  sleep 1
done
echo "TRACKING; screenshot in ${AFTER_TRACKING_S} s"
# rviz's main window fills the screen (its size comes from config/landing.rviz otherwise).
window=$(xdotool search --name "rviz" 2>/dev/null | tail -1 || true)
if [ -n "$window" ]; then xdotool windowmove "$window" 0 0 windowsize "$window" $WIDTH $HEIGHT || true; fi
sleep "$AFTER_TRACKING_S"
mkdir -p "$(dirname "$OUT")"
import -window root "$OUT"
echo "wrote $OUT"
