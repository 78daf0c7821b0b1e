# The sun blinds the camera for 1.5 s, and later the lens is covered for 2 s (no beacons).
name: blinding

faults:
  blinding_intervals: [[12.0, 13.5]]   # most of the image saturated
  blackout_intervals: [[22.0, 24.0]]   # dark frames: no beacon visible
  dropped_frame_fraction: 0.02         # a few frames lost at random too
