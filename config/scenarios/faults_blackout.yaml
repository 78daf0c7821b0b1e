# Fault (issue 6): the lens covered for 2 s mid-approach (about 250 m out): no beacon in view,
# then the estimator must re-acquire. Evaluated by scripts/evaluate_faults.sh.
name: faults_blackout
max_duration_s: 22               # ~16 s of approach and flare, ~6 s of rollout

approach:                        # ci_short's 400 m approach, so 10 seeds of each fault run quickly
  start_distance_m: 400
  lateral_offset_m: 5
  vertical_offset_m: 2

faults:
  blackout_intervals: [[6.0, 8.0]]
