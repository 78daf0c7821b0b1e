# A 1500 m final approach (78 m up at the start): beacons start as faint dots near the horizon.
name: long_approach

approach:
  start_distance_m: 1500         # distance before the landing point at t = 0
  lateral_offset_m: 30           # initial offset left of the centreline
  vertical_offset_m: 8           # initial offset above the glide slope
scene:
  visibility_m: 6000             # clear air, so the far beacons are still seen
