# Some beacons are dead: two chosen ones plus a quarter of the rest, drawn per seed. The
# estimator is told the full layout.
name: dead_beacons

beacons:
  dead_indices: [1, 10]          # beacon indices of default.yaml's layout
  dead_fraction: 0.25            # of the remaining ones
