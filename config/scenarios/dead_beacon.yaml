# One dead beacon, drawn per seed among all of them (issue 4's "a dead beacon"). The estimator is
# told the full layout. dead_beacons.yaml is the harsher case of several.
name: dead_beacon

beacons:
  dead_indices: []
  dead_fraction: 0.0625          # of the 16: exactly one (rounded), a different one per seed
