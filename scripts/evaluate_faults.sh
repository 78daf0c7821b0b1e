#!/bin/bash
# Faults in flight (issue 6): every config/scenarios/faults_*.yaml over N seeds, through
# scripts/evaluate_accuracy.sh (simulate, replay with the bag tool, keep the per-frame CSV), then
# scripts/faults_report.py prints per fault the seeds within issue 4's bars, the seeds that
# declared LOST and re-acquired within 3 s after the fault ended, the seeds that never reported
# TRACKING beyond 3 sigma for more than 1 s, and fails when a seed fails.
#
#   scripts/evaluate_faults.sh [--seeds N] [--faults "blackout yaw_bias ..."] [--out DIR] [--jobs J]
#
# Defaults: 10 seeds, every faults_*.yaml, 2 runs at once. Heavy (about 60 runs): run under nice.
# Binaries as for evaluate_accuracy.sh (source the workspace's devel/setup.bash first).
set -euo pipefail
script_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
package_dir=$(dirname "$script_dir")
seeds=10
faults=""
out=""
jobs=2
while [[ $# -gt 0 ]]; do
  case "$1" in
    --seeds) seeds=$2; shift 2 ;;
    --faults) faults=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    -h|--help) sed -n '2,12p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "evaluate_faults.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
scenarios=""
if [[ -z $faults ]]; then
  for path in "$package_dir"/config/scenarios/faults_*.yaml; do scenarios+=" $(basename "$path" .yaml)"; done
else
  for fault in $faults; do scenarios+=" faults_$fault"; done
fi
[[ -n $out ]] || out=$(mktemp -d /tmp/beacon_landing_faults.XXXXXX)
mkdir -p "$out"
"$script_dir/evaluate_accuracy.sh" --seeds "$seeds" --scenarios "$scenarios" --out "$out" --jobs "$jobs" \
  --keep-csv --check none > "$out/accuracy_table.txt" || { cat "$out/accuracy_table.txt"; exit 1; }
grep -E "^  faults_.*: (simulation|evaluation)_failed" "$out/accuracy_table.txt" || true
# shellcheck disable=SC2086
/usr/bin/python3 "$script_dir/faults_report.py" "$out" "$package_dir/config/scenarios" $scenarios
