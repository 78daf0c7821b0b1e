# Heavy clutter: static hot spots as bright as beacons scattered near the runway (fixed in the
# world, so they move exactly like beacons: the hard case) and transient glints.
name: clutter

clutter:
  hot_spot_count: 40             # static bright points on the ground
  hot_spot_power_w: 30           # as bright as a beacon (each 0.3x..1.2x)
  hot_spot_min_x_m: -300         # scattered along x from here ...
  hot_spot_max_x_m: 900          # ... to here
  hot_spot_region_y_m: 50        # within +-50 m of the centreline
  glint_rate_hz: 10              # transient dots per second
  glint_max_frames: 3            # each lives 1..3 frames
  glint_level: 2.0               # integrated signal, full scales
