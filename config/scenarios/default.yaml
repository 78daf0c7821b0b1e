# The paper's setting: a 1000 m final approach on a 3 deg glide slope at 25 m/s towards 16 IR
# beacons in two lines of eight, seen by a 640x512 forward camera; mild turbulence, no clutter.
# Every key of a scenario appears here with its default value; other scenarios give only the keys
# they change (a missing key takes the value below, an unknown key is an error).
name: default                    # label written into generated files
max_duration_s: 0                # stop after this many seconds; 0: when the aircraft has stopped

site:
  runway_azimuth_deg: 107        # true bearing of the landing direction, clockwise from north
  runway_width_m: 30             # paved width, centred on the centreline
  runway_start_x_m: -150         # paved surface from this x (runway frame) ...
  runway_end_x_m: 900            # ... to this x
  magnetic_inclination_deg: 67   # dip of the Earth's field below the horizon
  magnetic_declination_deg: 8    # magnetic north east (+) of true north
  magnetic_field_t: 5.2e-5       # total field intensity, tesla

beacons:
  # Runway frame [x, y] in metres on the ground; x from -100 m to 600 m keeps beacons ahead
  # during the rollout.
  positions: [[-100, 12], [0, 12], [100, 12], [200, 12], [300, 12], [400, 12], [500, 12], [600, 12],
              [-100, -12], [0, -12], [100, -12], [200, -12], [300, -12], [400, -12], [500, -12], [600, -12]]
  power_w: 30                    # radiant power of each beacon (irradiance ~ power / r^2)
  diameter_m: 0.15               # emitter size, visible close up
  dead_indices: []               # indices into positions that never light
  dead_fraction: 0               # plus this fraction of the others, drawn per seed

approach:
  mode: synthetic                # synthetic (flown by a guidance law) or recorded (replayed CSV)
  recorded_csv: ""               # recorded mode: CSV path, relative to this file
  recorded_start_s: 0            # recorded mode: replay from this t_s of the CSV (0: from its start)
  start_distance_m: 1000         # synthetic: distance before the landing point at t = 0
  glide_slope_deg: 3             # in (0, 15]
  airspeed_mps: 25               # constant until touchdown
  lateral_offset_m: 15           # initial offset left (+) of the centreline, corrected by guidance
  vertical_offset_m: 5           # initial offset above (+) the glide slope, corrected by guidance
  angle_of_attack_deg: 3         # nose-up attitude above the flight path
  max_bank_deg: 20               # guidance bank limit
  flare_time_constant_s: 1.5     # exponential flare: dh/dt = -(h + h0) / tau
  touchdown_sink_mps: 0.3        # sink rate at touchdown (sets h0)
  rollout_deceleration_mps2: 2   # braking on the ground, until the stop
  stop_hold_s: 2                 # standing still this long ends the run
  ground_height_m: 0.8           # base_link height above the runway on the wheels

wind:
  crosswind_mps: 0               # from the right (+): blows towards +y; the aircraft crabs into it
  headwind_mps: 0                # along the runway, against the landing direction
  decrab: false                  # turn the nose onto the track before touchdown
  decrab_height_m: 4             # height at which the decrab begins

turbulence:
  attitude_sigma_deg: 0.3        # RMS of the smooth random roll, pitch and yaw disturbance
  gust_sigma_mps: 0.4            # RMS of the lateral and vertical gust velocity
  time_constant_s: 1.5           # correlation time of both

camera:
  width: 640                     # pixels
  height: 512
  fx: 900                        # focal lengths and principal point, pixels
  fy: 900
  cx: 319.5
  cy: 255.5
  distortion_model: plumb_bob    # plumb_bob (5 coefficients), rational_polynomial (8) or none
  distortion: [-0.05, 0.01, 0, 0, 0]
  rate_hz: 25                    # frame rate
  bits: 8                        # 8: mono8; 16: mono16 with 12 significant bits
  mount:
    xyz_m: [1.0, 0.0, 0.1]       # camera position in base_link
    rpy_deg: [0, 5, 0]           # x-forward camera body in base_link; pitch 5: looks 5 deg down
  exposure: 1.0                  # relative exposure at the start (exposure_command changes it)
  psf_sigma_px: 0.7              # Gaussian optical blur
  responsivity: 7.0e4            # integrated signal (full scales) per W/m^2 at exposure 1
  full_well_electrons: 20000     # sets the shot noise: a full pixel holds this many electrons
  read_noise: 0.003              # RMS, fraction of full scale
  fixed_pattern_gain_sigma: 0.01 # per-pixel gain spread (fixed per seed)
  fixed_pattern_offset_sigma: 0.002  # per-pixel offset spread, fraction of full scale
  blooming_fraction: 0.05        # share of the charge beyond full well spilled along the column

scene:
  sky_horizon_level: 0.16        # background levels, fractions of full scale at exposure 1
  sky_zenith_level: 0.06
  ground_level: 0.12
  ground_texture_contrast: 0.25  # RMS relative modulation of the ground by its texture
  runway_level: 0.07             # pavement (its texture is weaker)
  visibility_m: 5000             # extinction length: beacons dim and the ground fades into haze
  seed_offset: 0                 # changes the ground texture without changing the seed

clutter:
  hot_spot_count: 0              # static bright points on the ground (move with the beacons)
  hot_spot_power_w: 30           # their power (each drawn between 0.3x and 1.2x of this)
  hot_spot_min_x_m: -300         # scattered over this stretch of x ...
  hot_spot_max_x_m: 900
  hot_spot_region_y_m: 60        # ... and within +-this of the centreline
  glint_rate_hz: 0               # transient bright dots per second
  glint_max_frames: 3            # each lasts 1..this many frames
  glint_level: 1.5               # integrated signal, full scales (a beacon at 1 km: ~1.7)

faults:
  dropped_frame_fraction: 0      # frames lost at random
  dropped_intervals: []          # [[start_s, end_s], ...] without frames
  blinding_intervals: []         # sun glare saturating most of the image
  blackout_intervals: []         # lens covered: dark frames

imu:
  rate_hz: 100
  mount:
    xyz_m: [0.1, 0.0, 0.0]
    rpy_deg: [0, 0, 90]          # mounted turned 90 deg: exercises the extrinsics
  yaw_bias_deg: 4                # constant heading error of the attitude solution
  yaw_drift_deg_per_min: 0.5     # plus this slow drift
  roll_pitch_error_deg: 0.3      # sigma of constant roll/pitch offsets, drawn per seed
  orientation_noise_deg: 0.05    # white noise on the attitude, each axis
  gyro_noise_radps: 0.002        # white noise on the rates
  gyro_bias_radps: 0.001         # sigma of the constant gyro bias, drawn per seed
  accel_noise_mps2: 0.05         # white noise on the specific force
  accel_bias_mps2: 0.1           # sigma of the constant accelerometer bias, drawn per seed

altimeter:
  rate_hz: 20
  mount:
    xyz_m: [0.2, 0.0, -0.2]
    rpy_deg: [0, 90, 0]          # +x points down
  noise_m: 0.05                  # white range noise
  outlier_fraction: 0.02         # readings replaced by a uniform draw in [min, max] range
  min_range_m: 0.1               # closer: -inf
  max_range_m: 40                # farther: +inf
  field_of_view_deg: 3

magnetometer:
  rate_hz: 50
  mount:
    xyz_m: [0.3, 0.1, 0.0]
    rpy_deg: [180, 0, 45]        # upside down and turned: exercises the extrinsics
  noise_t: 2.0e-7                # white noise, each axis
  hard_iron_t: [1.0e-6, -0.5e-6, 0.8e-6]  # constant offset in the sensor frame

prior:                           # INS guess handed to the estimator (--estimator-params)
  sigma_xy_m: 100                # horizontal error sigma of the initial pose
  sigma_z_m: 10                  # vertical error sigma
  sigma_yaw_deg: 5               # heading error sigma
  yaw_bias_deg: 0                # plus this constant heading error (an INS whose heading is off)
