# Fault (issue 6): 30% of the beacons dead, drawn per seed; the estimator is told the full layout.
# Evaluated by scripts/evaluate_faults.sh; keys not given take the values of default.yaml.
name: faults_dead_beacons
max_duration_s: 22               # ~16 s of approach and flare, ~6 s of rollout

approach:                        # ci_short's 400 m approach, so 10 seeds of each fault run quickly
  start_distance_m: 400
  lateral_offset_m: 5
  vertical_offset_m: 2

beacons:
  dead_fraction: 0.3
