# An INS whose heading is several degrees off: the attitude solution the IMU publishes and the
# prior handed to the estimator share a 7 deg heading error (on top of the prior's random 5 deg),
# and the attitude drifts faster. The estimator must take its heading from the beacons (and the
# magnetometer), not from the INS.
name: yaw_bias

imu:
  yaw_bias_deg: 7                # constant heading error of the attitude solution
  yaw_drift_deg_per_min: 1.5     # plus this drift

prior:
  yaw_bias_deg: 7                # the INS prior carries the same heading error
