# Exposure control from 1500 m to touchdown (README "Exposure control"): weak beacons at dusk in
# light haze, seen through a narrow-band filter, so no fixed exposure keeps them all usable.
#
# Photometry (ir_renderer: integrated signal S = responsivity * P / r^2 * exp(-r / visibility) *
# exposure, in full scales; the brightest pixel of a point source takes ~0.28 S, PSF sigma 0.7 px):
# - 1500 m: S = 7e4 * 4 / 1500^2 * exp(-0.375) = 0.086 at exposure 1: the peak stands ~0.024
#   above the background, under detector/min_contrast (0.03): the beacons are not detected. At
#   exposure 5 (exposure/max) they stand ~0.12 above it.
# - 50 m (the nearest beacons in view on short final): S = 110 at exposure 1; at exposure 25 it
#   is 2800, and with blooming_fraction 0.15 the charge beyond the full well spills ~200 px up and
#   down the column: a streak as tall as the image whose centroid is not the beacon's.
# - The background (dusk, narrow band): 3 % of full scale at the horizon, so exposure 25 keeps
#   the sky at 0.75 and the far beacons are still seen there.
# 4 W of radiant power in the filter's band is a modest IR LED cluster; 4 km is light haze; 0.15
# of the excess charge spilled is a sensor with weak anti-blooming.
name: long_range_exposure

beacons:
  power_w: 4                     # radiant power of each beacon
approach:
  start_distance_m: 1500         # 78 m up at the start on the 3 deg glide slope
  lateral_offset_m: 20
  vertical_offset_m: 5
scene:
  visibility_m: 4000             # light haze
  sky_horizon_level: 0.03        # dusk through a narrow-band filter: little background
  sky_zenith_level: 0.01
  ground_level: 0.025
  runway_level: 0.015
camera:
  exposure: 1.0                  # without exposure control; the closed loop starts at exposure/initial
  blooming_fraction: 0.15        # weak anti-blooming
