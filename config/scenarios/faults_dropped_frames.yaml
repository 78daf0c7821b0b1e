# Fault (issue 6): frames lost: 10% at random all along, and every frame for 0.5 s mid-approach.
# Evaluated by scripts/evaluate_faults.sh.
name: faults_dropped_frames
max_duration_s: 22               # ~16 s of approach and flare, ~6 s of rollout

approach:                        # ci_short's 400 m approach, so 10 seeds of each fault run quickly
  start_distance_m: 400
  lateral_offset_m: 5
  vertical_offset_m: 2

faults:
  dropped_frame_fraction: 0.1
  dropped_intervals: [[9.0, 9.5]]
