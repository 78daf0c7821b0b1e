# Estimator parameters for the demo: the runway of config/scenarios/default.yaml and an INS
# prior drawn for seed 1 (regenerate: landing_sim_bag --scenario config/scenarios/default.yaml
#   --seed 1 --output /tmp/x.bag --estimator-params config/demo_estimator.yaml).
runway:
  azimuth_deg: 107
  beacons:
    - [-100, 12]
    - [0, 12]
    - [100, 12]
    - [200, 12]
    - [300, 12]
    - [400, 12]
    - [500, 12]
    - [600, 12]
    - [-100, -12]
    - [0, -12]
    - [100, -12]
    - [200, -12]
    - [300, -12]
    - [400, -12]
    - [500, -12]
    - [600, -12]
magnetic_declination_deg: 8
initial_pose:
  x: -1024.0884787206119
  y: -186.07244580447144
  z: 47.216174799040679
  yaw_deg: 2.7332698609597741
initial_sigma:
  xy: 100
  z: 10
  yaw_deg: 5
filter:
  initial_speed_mps: 25
