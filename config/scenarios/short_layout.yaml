# Another layout and approach: eight beacons 200 m apart in two lines 40 m apart, the last ones
# 400 m past the threshold, a 4.5 deg glide slope at 32 m/s from 25 m right of the centreline.
# The rollout ends past most of the layout: near the stop only the last pair is in view, so the
# estimator must declare LOST there and must not re-acquire a pose that explains two lights.
name: short_layout

beacons:
  positions: [[-200, 20], [0, 20], [200, 20], [400, 20], [-200, -20], [0, -20], [200, -20], [400, -20]]

approach:
  glide_slope_deg: 4.5
  airspeed_mps: 32
  lateral_offset_m: -25
