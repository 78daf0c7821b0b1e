# 5 m/s crosswind from the right: the aircraft flies the centreline crabbed into the wind
# (heading ~12 deg right of the track, the runway well off the image centre but inside the
# +-19.6 deg field of view) and decrabs just before touchdown. crosswind_strong.yaml blows harder.
name: crosswind

wind:
  crosswind_mps: 5               # from the right, blowing towards +y
  headwind_mps: 2                # a little along the runway too
  decrab: true                   # nose onto the track before touchdown
  decrab_height_m: 4             # starting at this height

turbulence:
  attitude_sigma_deg: 0.6        # gusty with the wind
  gust_sigma_mps: 0.8
