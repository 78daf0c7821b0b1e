#!/usr/bin/env bash
# Installs the Debian packages beacon_landing needs (when missing) and builds it in a throwaway
# catkin workspace at $BEACON_LANDING_WS (default: .ws inside the repository).
# Usage: scripts/setup.sh [--with-tests]   then   . "$BEACON_LANDING_WS/devel/setup.bash"
#        scripts/setup.sh --packages-only  (the packages, no build: .ci/run, before its two builds)
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
ws=${BEACON_LANDING_WS:-$repo/.ws}
# Debian's interpreter must come first: catkin's templates need catkin_pkg (ROS_ON_DEBIAN, trap 1).
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH

packages=(
  ros-base-dev libnodeletlib-dev libnodeletlib-tools libcv-bridge-dev libimage-transport-dev
  libtf2-ros-dev libtf2-geometry-msgs-dev libtf2-eigen-dev tf2-tools python3-tf2-ros
  libimage-geometry-dev libcamera-info-manager-dev libdiagnostic-updater-dev
  libdynamic-reconfigure-config-init-mutex-dev python3-dynamic-reconfigure
  librosbag-dev python3-rosbag librostest-dev python3-rostest catkin
  libopencv-dev libeigen3-dev libgtest-dev libbenchmark-dev libyaml-cpp-dev
  python3-matplotlib python3-numpy python3-yaml
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${#missing[@]} Debian packages: ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

[ "${1:-}" = "--packages-only" ] && exit 0

mkdir -p "$ws/src"
ln -sfn "$repo" "$ws/src/beacon_landing"
cd "$ws"
targets=()
[ "${1:-}" = "--with-tests" ] && targets=(all tests)
catkin_make -j2 "${targets[@]}" -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 \
  > "$ws/build.log" 2>&1 || { tail -n 60 "$ws/build.log"; echo "setup: build failed, full log in $ws/build.log"; exit 1; }
echo "setup: built beacon_landing in $ws (log: $ws/build.log)"
