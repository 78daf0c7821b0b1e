# 8 m/s crosswind from the right: the aircraft flies the centreline crabbed into the wind
# (heading ~18 deg right of the track) and decrabs just before touchdown. The default camera sees
# +-19.6 deg horizontally, so the runway sits at the edge of the image and leaves it with every
# gust: beyond what the beacons can support (crosswind.yaml is the accuracy scenario).
name: crosswind_strong

wind:
  crosswind_mps: 8               # from the right, blowing towards +y
  headwind_mps: 2                # a little along the runway too
  decrab: true                   # nose onto the track before touchdown
  decrab_height_m: 4             # starting at this height

turbulence:
  attitude_sigma_deg: 0.6        # gusty with the wind
  gust_sigma_mps: 0.8
