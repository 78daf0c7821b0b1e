#!/usr/bin/env bash
# The main job: set up and build (scripts/setup.sh), simulate a landing, run the estimator on it
# offline, print the accuracy report and draw the pictures.
#
# Usage: scripts/main_job.sh [--scenario NAME|FILE] [--seed N]
#   --scenario  a file, or a name under config/scenarios/ (default: default)
#   --seed      seed of the simulation (default: 1); the same seed gives the same landing
# Everything goes to output/<scenario>_seed<N>/ in the repository.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
scenario=default
seed=1

usage() { sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'; }
while (($#)); do
  case "$1" in
    --scenario) scenario=${2:?--scenario needs a value}; shift 2 ;;
    --seed) seed=${2:?--seed needs a value}; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "main_job: unknown option $1" >&2; usage >&2; exit 1 ;;
  esac
done
[[ "$seed" =~ ^[0-9]+$ ]] || { echo "main_job: --seed must be a non-negative integer, not '$seed'" >&2; exit 1; }

if [ -f "$scenario" ]; then
  scenario_file=$(cd "$(dirname "$scenario")" && pwd)/$(basename "$scenario")
elif [ -f "$repo/config/scenarios/$scenario.yaml" ]; then
  scenario_file=$repo/config/scenarios/$scenario.yaml
else
  known=("$repo"/config/scenarios/*.yaml)
  known=("${known[@]##*/}")
  echo "main_job: no scenario '$scenario'; known: ${known[*]%.yaml}" >&2
  exit 1
fi

"$repo/scripts/setup.sh"
ws=${BEACON_LANDING_WS:-$repo/.ws}
# setup.bash reads unset variables; Debian's python must stay first on PATH (ROS_ON_DEBIAN, trap 1).
set +u
# shellcheck disable=SC1091
source "$ws/devel/setup.bash"
set -u
export PATH=/usr/bin:/bin:$PATH
bin=$ws/devel/lib/beacon_landing

name=$(basename "$scenario_file" .yaml)_seed$seed
out=$repo/output/$name
mkdir -p "$out"

echo "main_job: simulating $scenario_file with seed $seed"
start=$(date +%s)
"$bin/landing_sim_bag" --scenario "$scenario_file" --seed "$seed" --output "$out/landing.bag" \
  --estimator-params "$out/estimator_params.yaml"

echo "main_job: running the estimator on the bag"
"$bin/landing_bag_eval" --bag "$out/landing.bag" --params "$out/estimator_params.yaml" \
  --csv "$out/frames.csv" --report "$out/report.txt" --output-bag "$out/estimates.bag" --quiet

"$repo/scripts/plot_landing.py" "$out/frames.csv" --params "$out/estimator_params.yaml" \
  --output-dir "$out" --title "$name: estimated vs true landing" > /dev/null

cat <<EOF

main_job: done in $(($(date +%s) - start)) s after the build. In $out:
  report.txt              the report above, plus key=value lines for scripts
  landing_overview.png    top and side view (as the paper's Fig. 6), errors vs distance, state
  landing_trajectory.png, landing_errors.png, landing_state.png   the same, one subject each
  frames.csv              every frame: estimate, covariance, truth, errors
  landing.bag, estimates.bag, estimator_params.yaml   the simulated input, the estimates, the parameters
EOF
