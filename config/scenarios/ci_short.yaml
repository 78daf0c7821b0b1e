# Short scenario for CI: starts 400 m out (about 21 m up) and ends a few seconds after touchdown,
# so a bag is written and replayed in seconds. Keys not given take the values of default.yaml.
name: ci_short
max_duration_s: 22               # ~16 s of approach and flare, ~6 s of rollout

approach:
  start_distance_m: 400          # distance before the landing point at t = 0
  lateral_offset_m: 5            # initial offset left of the centreline
  vertical_offset_m: 2           # initial offset above the glide slope
