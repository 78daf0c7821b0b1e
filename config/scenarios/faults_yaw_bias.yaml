# Fault (issue 6): the INS heading off by 8 degrees (default.yaml: 4). Evaluated by
# scripts/evaluate_faults.sh.
name: faults_yaw_bias
max_duration_s: 22               # ~16 s of approach and flare, ~6 s of rollout

approach:                        # ci_short's 400 m approach, so 10 seeds of each fault run quickly
  start_distance_m: 400
  lateral_offset_m: 5
  vertical_offset_m: 2

imu:
  yaw_bias_deg: 8
