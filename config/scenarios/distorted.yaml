# A wide-angle 1280x1024 camera with a strong rational_polynomial lens, 12-bit mono16 output,
# and a different layout: three lines (edges and centreline) of unevenly spaced beacons.
name: distorted

beacons:
  positions: [[-80, 15], [20, 15], [150, 15], [300, 15], [450, 15], [650, 15],
              [-80, -15], [20, -15], [150, -15], [300, -15], [450, -15], [650, -15],
              [-40, 0], [80, 0], [250, 0], [500, 0]]

camera:
  width: 1280                    # pixels
  height: 1024
  fx: 1000                       # focal lengths and principal point, pixels (~70 deg wide)
  fy: 1000
  cx: 645.2
  cy: 508.7
  distortion_model: rational_polynomial   # k1 k2 p1 p2 k3 k4 k5 k6
  distortion: [0.25, -0.02, 0.0005, -0.0003, 0.0, 0.5, 0.03, 0.0]   # ~21% barrel at the corners
  bits: 16                       # mono16, 12 significant bits
  psf_sigma_px: 0.9              # a softer lens
