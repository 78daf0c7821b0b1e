#!/bin/bash
# The multi-seed accuracy evaluation of issue 4, as one command.
#
#   scripts/evaluate_accuracy.sh [--seeds N] [--scenarios "default crosswind ..."] [--quick]
#                                [--first-seed S] [--jobs J] [--out DIR] [--bin-dir DIR]
#                                [--check none|issue4|loose] [--keep-csv]
#
# For each scenario (config/scenarios/NAME.yaml) and seed: simulate (landing_sim_bag), evaluate
# (landing_bag_eval, which also computes each frame's Cramer-Rao bound), delete the bag (hundreds
# of MB), keep the per-run report (OUT/NAME/seedN.report, with its key=value lines) and the
# generated estimator parameters. Then scripts/accuracy_table.py prints ONE table: per scenario
# and band the worst max error over the seeds, the RMS over all seeds' frames, the RMS bound, the
# worst max |yaw| error, the worst convergence time (from the beacons becoming detectable) and the
# minimum per-axis 3-sigma fraction, with the targets of issue 4 beside and failures marked.
#
# Defaults: 10 seeds (1..10) of "default crosswind clutter dead_beacon yaw_bias distorted" (issue 4's
# six: a crosswind crab, static hot spots, a dead beacon, a yaw bias, a distorted camera), 2 runs
# at once. dead_beacons (several dead: two chosen and a quarter of the rest) is the harsher case,
# run with --scenarios.
# --quick: ci_short with 3 seeds (what the CI test test_accuracy_quick runs, with --check loose).
# --check: exit 1 when the table misses the named targets (issue4: the issue's bars; loose: the
#          regression bars of accuracy_table.py); default none: print only (exit 1 only when a
#          run crashed).
# Binaries: --bin-dir, else $LANDING_BIN_DIR, else $CATKIN_DEVEL_PREFIX/lib/beacon_landing, else
# catkin_find (source the workspace's devel/setup.bash first).
set -euo pipefail
export PATH=/usr/bin:/bin:$PATH   # Debian's python first (ROS_ON_DEBIAN.md, trap 1)

script_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
package_dir=$(dirname "$script_dir")

seeds=10
first_seed=1
scenarios="default crosswind clutter dead_beacon yaw_bias distorted"
jobs=2
out=""
bin_dir="${LANDING_BIN_DIR:-}"
check=none
keep_csv=0
quick=0

usage() { sed -n '2,25p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }

while [[ $# -gt 0 ]]; do
  case "$1" in
    --seeds) seeds=$2; shift 2 ;;
    --first-seed) first_seed=$2; shift 2 ;;
    --scenarios) scenarios=$2; shift 2 ;;
    --quick) quick=1; shift ;;
    --jobs) jobs=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --bin-dir) bin_dir=$2; shift 2 ;;
    --check) check=$2; shift 2 ;;
    --keep-csv) keep_csv=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "evaluate_accuracy.sh: unknown option $1" >&2; usage >&2; exit 2 ;;
  esac
done
if [[ $quick == 1 ]]; then
  scenarios=ci_short
  seeds=3
fi
[[ $seeds =~ ^[1-9][0-9]*$ ]] || { echo "evaluate_accuracy.sh: --seeds needs a count >= 1" >&2; exit 2; }
[[ $first_seed =~ ^[0-9]+$ ]] || { echo "evaluate_accuracy.sh: --first-seed needs a number" >&2; exit 2; }
[[ $jobs =~ ^[12]$ ]] || { echo "evaluate_accuracy.sh: --jobs is 1 or 2 (2 cores shared)" >&2; exit 2; }
case "$check" in none|issue4|loose) ;; *) echo "evaluate_accuracy.sh: --check none|issue4|loose" >&2; exit 2 ;; esac

if [[ -z $bin_dir ]]; then
  if [[ -n ${CATKIN_DEVEL_PREFIX:-} && -x ${CATKIN_DEVEL_PREFIX}/lib/beacon_landing/landing_bag_eval ]]; then
    bin_dir=${CATKIN_DEVEL_PREFIX}/lib/beacon_landing
  elif command -v catkin_find > /dev/null; then
    found=$(catkin_find --first-only beacon_landing landing_bag_eval 2> /dev/null || true)
    [[ -n $found ]] && bin_dir=$(dirname "$found")
  fi
fi
sim=$bin_dir/landing_sim_bag
evaluator=$bin_dir/landing_bag_eval
for tool in "$sim" "$evaluator"; do
  [[ -x $tool ]] || { echo "evaluate_accuracy.sh: no executable $tool (build landing_sim_bag and landing_bag_eval; pass --bin-dir)" >&2; exit 2; }
done
for name in $scenarios; do
  [[ -f $package_dir/config/scenarios/$name.yaml ]] || { echo "evaluate_accuracy.sh: no scenario config/scenarios/$name.yaml" >&2; exit 2; }
done

[[ -n $out ]] || out=$(mktemp -d /tmp/beacon_landing_accuracy.XXXXXX)
mkdir -p "$out"
bag_dir=$(mktemp -d "${TMPDIR:-/tmp}/beacon_landing_bags.XXXXXX")
trap 'rm -rf "$bag_dir"' EXIT
# Each job's bag lives here until its replay ends; the distorted scenario's (1280x1024 mono16)
# take 3.4 GB. A full disk shows only as "simulation_failed", so say so before starting.
free_kb=$(df -Pk "$bag_dir" | awk 'NR == 2 { print $4 }')
need_kb=$((jobs * 4 * 1024 * 1024))
if [[ $free_kb =~ ^[0-9]+$ ]] && (( free_kb < need_kb )); then
  echo "evaluate_accuracy.sh: warning: $((free_kb / 1024 / 1024)) GB free for the bags in $(dirname "$bag_dir"); a large" \
       "scenario's bag takes up to 3.4 GB and $jobs are written at once (set TMPDIR elsewhere or --jobs 1)" >&2
fi

# One run: NAME SEED. Writes OUT/NAME/seedSEED.{report,yaml,log[,csv]} and OUT/NAME/seedSEED.status.
run_one() {
  local name=$1 seed=$2
  local dir=$out/$name base=$out/$name/seed$2 bag=$bag_dir/$1-seed$2.bag
  mkdir -p "$dir"
  local start=$SECONDS status=ok
  if ! "$sim" --scenario "$package_dir/config/scenarios/$name.yaml" --seed "$seed" --output "$bag" \
       --estimator-params "$base.yaml" > "$base.log" 2>&1; then
    status="simulation_failed"
  else
    local csv_args=()
    [[ $keep_csv == 1 ]] && csv_args=(--csv "$base.csv")
    if ! "$evaluator" --bag "$bag" --params "$base.yaml" --report "$base.report" --quiet "${csv_args[@]}" \
         >> "$base.log" 2>&1; then
      status="evaluation_failed"
    fi
  fi
  rm -f "$bag"
  echo "$status" > "$base.status"
  echo "  $name seed $seed: $status ($((SECONDS - start)) s)"
}
export -f run_one
export out bag_dir sim evaluator package_dir keep_csv

echo "Evaluating scenarios [$scenarios], seeds $first_seed..$((first_seed + seeds - 1)), $jobs at once; reports in $out"
for name in $scenarios; do
  for ((s = first_seed; s < first_seed + seeds; ++s)); do
    rm -f "$out/$name/seed$s.report" "$out/$name/seed$s.status"
    echo "$name $s"
  done
done | xargs -P "$jobs" -L 1 bash -c 'run_one "$0" "$1"'

table_args=(--check "$check" --first-seed "$first_seed" --seeds "$seeds")
# shellcheck disable=SC2086
/usr/bin/python3 "$script_dir/accuracy_table.py" "${table_args[@]}" "$out" $scenarios
