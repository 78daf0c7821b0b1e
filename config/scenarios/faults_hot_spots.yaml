# Fault (issue 6): static hot spots as bright as beacons near the runway (fixed in the world, so
# they move exactly like beacons). Evaluated by scripts/evaluate_faults.sh.
name: faults_hot_spots
max_duration_s: 22               # ~16 s of approach and flare, ~6 s of rollout

approach:                        # ci_short's 400 m approach, so 10 seeds of each fault run quickly
  start_distance_m: 400
  lateral_offset_m: 5
  vertical_offset_m: 2

clutter:
  hot_spot_count: 20
  hot_spot_power_w: 30           # a beacon's power (each spot 0.3x..1.2x)
  hot_spot_min_x_m: -300
  hot_spot_max_x_m: 900
  hot_spot_region_y_m: 50
