# Parameters of beacon_landing/LandingEstimatorNodelet (and landing_estimator_node), loaded into
# the nodelet's private namespace by launch/landing_estimator.launch. Every parameter is listed
# with its default; a key left out keeps that default. Bad values (wrong type, NaN, out of range,
# equal frame names) make the nodelet refuse to start with an error naming the parameter.
# Angles are in degrees here (the key says so), distances in metres, times in seconds.

# --- Frames --------------------------------------------------------------------------------
runway_frame: runway        # default "runway". Origin at the landing point on the centreline,
                            # x along the landing direction, y left, z up.
base_frame: base_link       # default "base_link". The aircraft body frame (x forward, y left, z up).
odom_frame: ""              # default "" (none). When set, tf runway -> odom_frame is published,
                            # computed from the existing odom_frame -> base_frame (like amcl's
                            # map -> odom); otherwise tf runway -> base_frame.
publish_tf: true            # default true. false: publish no tf at all.
transform_tolerance_s: 0.1  # default 0.1 s. runway -> odom is future-dated by this much.

# --- Runway --------------------------------------------------------------------------------
runway:
  azimuth_deg: 0.0          # default 0 deg. True bearing of the landing direction, clockwise
                            # from north (aviation convention); relates the IMU's ENU yaw to the
                            # runway frame.
  # Required (default: empty, which is refused). Beacon positions [x, y] in metres in the runway
  # frame, on the ground plane. This example: two approach lights on the centreline, then pairs
  # either side of a 30 m wide runway.
  beacons: [[-300, 0], [-150, 0], [0, 15], [0, -15], [300, 15], [300, -15], [600, 15], [600, -15]]
magnetic_declination_deg: 0.0  # default 0 deg, east positive (magnetic north = true north + this).

# --- Prior (the INS estimate where the approach starts; runway frame) ------------------------
initial_pose:
  x: -1000.0                # default -1000 m
  y: 0.0                    # default 0 m
  z: 52.0                   # default 52 m (about a 3 degree glide slope at 1 km)
  yaw_deg: 0.0              # default 0 deg, in the runway frame (0: flying along the runway)
initial_sigma:
  xy: 100.0                 # default 100 m, horizontal standard deviation of the prior
  z: 10.0                   # default 10 m
  yaw_deg: 5.0              # default 5 deg
random_seed: 1              # default 1. 0 seeds from the clock (runs differ).

# --- Beacon detector (the paper's Fig. 3) ---------------------------------------------------
detector:
  k_sigma: 2.5              # default 2.5. A light stands this many local standard deviations
                            # above the local mean.
  window_px: 48             # default 48 px. Side of the local neighbourhood for mean and std.
  min_contrast: 0.03        # default 0.03, fraction of the encoding's full scale. Absolute floor
                            # on peak minus local mean (rejects noise in flat dark frames).
  min_support: 0.3          # default 0.3. The 4 neighbours' summed excess over the background,
                            # as a fraction of the peak's: a light spreads, a hot pixel does not.
  max_detections: 64        # default 64. Strongest kept per frame; bounds the time per frame.
  min_separation_px: 3.0    # default 3 px. Closer peaks are one light.
  max_blob_area_px: 2500    # default 2500 px. Cap on the centroid region of one light.
  significant_bits: 0       # default 0 (all 16). Bits used by mono16 data, e.g. 12.

# --- Particle filter -------------------------------------------------------------------------
filter:
  particle_count: 2000      # default 2000
  # Beacon likelihood w = exp(-gain * sum D/(D+P)^q) over the distance field D.
  robust_p_px: 1.0          # default 1 px. The paper's P while tracking.
  robust_q: 1.0             # default 1. The paper's q (1: each beacon's cost saturates at 1).
  acquisition_p_px: 8.0     # default 8 px. Wider P while acquiring (a larger basin).
  max_distance_px: 48.0     # default 48 px. Distances saturate here; unseen beacons cost this.
  unexplained_light_cost: 0.5  # default 0.5. Cost per strong light that no beacon explains.
  likelihood_gain: 1.0      # default 1. Log-weight per unit of robust cost.
  # Resampling and exploration.
  resample_ess_ratio: 0.5   # default 0.5. Systematic resampling when ESS < ratio * particle_count.
  acquisition_min_ess_ratio: 0.2  # default 0.2. While acquiring, tempering keeps ESS above this.
  injection_ratio: 0.01     # default 0.01. Fraction of particles probing along the runway per frame.
  injection_span_m: 150.0   # default 150 m. Half-width of those probes' jumps.
  injection_confirm_s: 3.0  # default 3 s. Probing goes on this long into TRACKING.
  refinement_injection_ratio: 0.02  # default 0.02. Fraction of particles drawn per frame from the
                            # refined pose and its covariance (while it converges): far out the cloud
                            # can drift metres along a flat valley of the likelihood away from it.
  hypothesis_ratio: 0.2     # default 0.2. While acquiring, share of particles placed on pose
                            # hypotheses computed from pairs of lights, cast at the cloud's pitch
                            # and 1 and 2 attitude_sigma_deg either side.
  roughening: 0.5           # default 0.5. Jitter after resampling, fraction of spread * N^(-1/9).
  # Motion model.
  yaw_noise_deg: 0.2        # default 0.2 deg per sqrt(s), added to the IMU's yaw change.
  position_noise_m: 0.3     # default 0.3 m per sqrt(s).
  track_noise_deg: 1.0      # default 1 deg per sqrt(s), random walk of the movement azimuth.
  climb_noise_deg: 0.5      # default 0.5 deg per sqrt(s), random walk of the movement pitch.
  speed_noise_mps: 2.0      # default 2 m/s per sqrt(s), random walk of the speed.
  # Prior of the movement (the pose prior is initial_pose / initial_sigma above).
  initial_speed_mps: 25.0   # default 25 m/s, prior mean ground speed.
  initial_speed_sigma_mps: 3.0   # default 3 m/s
  initial_climb_deg: -3.0   # default -3 deg, prior flight-path angle (negative: descending).
  initial_climb_sigma_deg: 1.5   # default 1.5 deg
  initial_track_deg: 0.0    # default 0 deg, prior ground track in the runway frame. On final the
                            # track follows the runway whatever the heading (a crosswind crabs the nose).
  initial_track_sigma_deg: 10.0  # default 10 deg, its spread (intercept angle).
  # Altimeter and magnetometer likelihoods.
  altimeter_sigma_m: 0.3    # default 0.3 m
  altimeter_outlier_ratio: 0.1   # default 0.1, mixture weight of altimeter outliers.
  altimeter_max_age_s: 0.1  # default 0.1 s. Older readings are not used for a frame.
  heading_sigma_deg: 5.0    # default 5 deg, magnetometer heading likelihood.
  heading_max_age_s: 0.2    # default 0.2 s. Older magnetometer readings are not used.
  # Lifecycle.
  lost_timeout_s: 1.0       # default 1 s without usable beacons -> LOST. Also the longest the position
                            # smoother coasts on the IMU through tracked frames without a fix.
  min_matched_beacons: 3    # default 3. Fewer matched beacons, or fewer distinct lights under the
                            # matched ones (a pose far behind matches several far beacons to one
                            # light): the frame is not usable.
  min_matched_ratio: 0.5    # default 0.5 of the visible beacons nearest the camera, as many as
                            # lights were detected (far out only the nearest few are bright enough),
                            # matched for a usable frame.
  prior_gate_sigmas: 3.0    # default 3. While initialising, an estimate farther than this many
                            # sigmas horizontally from the INS prior (carried forward by the prior
                            # motion below, its sigmas grown with time) is not usable: far out a
                            # wrong pose 600 m behind explained the few nearest lights and was tracked.
  match_radius_px: 3.0      # default 3 px. A beacon within this of a light is matched.
  mode_radius_m: 40.0       # default 40 m. The estimate is the mean of the particles this close
                            # to the best one.
  min_mode_mass: 0.8        # default 0.8. Weight that mode must hold for a frame to be usable.
  acquire_frames: 5         # default 5 usable frames in a row to declare TRACKING.
  reseed_frames: 10         # default 10 poor frames in a row (lights in view, fewer matched than
                            # the two bounds above; a spread cloud is not poor) before re-seeding:
                            # while initialising, from the prior carried forward by the prior
                            # motion above (its sigmas grown with time); after a loss, around
                            # the estimate, lost_spread_growth times its sigma.
  lost_spread_growth: 2.0   # default 2. Re-seed spread after LOST, multiple of the last sigma.
  imu_timeout_s: 1.0        # default 1 s. Coast without IMU this long, then LOST.
  imu_max_extrapolation_s: 0.1   # default 0.1 s. The core skips images further than this ahead
                            # of the newest IMU sample (see also max_future_s below).
  # Gauss-Newton refinement of the estimate.
  refine: true              # default true. Polishes the estimate on the associated beacons.
  # The IMU's roll and pitch error is part of each particle's state (see particle_set.hpp).
  attitude_sigma_deg: 0.5   # default 0.5 deg. Sigma of that error, each axis.
  attitude_offset_time_constant_s: 60.0  # default 60 s. Correlation time of that error (it wanders
                            # by attitude_sigma_deg over about this time).
  max_attitude_offset_deg: 2.0  # default 2 deg (4 sigma), at most 5. No particle's offset goes beyond:
                            # far out a wrong pose 25 m too low explained the nearest lights with a
                            # 2.4 deg pitch offset, reached by roughening, and was tracked for 4 s.
  centroid_sigma_px: 0.3    # default 0.3 px. Detector centroid noise assumed by the refinement
                            # (the simulator's is 0.08 px; the rest is room for lens-model and blob
                            # errors). Smaller trusts the lights more against the attitude prior:
                            # 0.2 converged seconds sooner from 1000 m but let roll, which the
                            # lights tell least far out, wander 1.3 deg; 0.15 also put 8-13 % of
                            # the 500 m band's heights beyond 3 sigma.
  refine_min_relative_amplitude: 0.2  # default 0.2. The refinement leaves out a light fainter than
                            # this fraction of the median amplitude (peak above the local mean) of
                            # the lights associated to beacons. Close in the ground's texture gives
                            # faint lights, one of which may lie near a dead beacon's projection or
                            # near a beacon projected a few pixels off: on the simulated approaches
                            # beacons' lights stood at least 0.29 of that median, texture at most
                            # 0.11. 0 uses every light.
  refine_max_blob_growth: 1.25  # default 1.25, 0 never. Close in (where the test above does not
                            # run) a light whose blob radius exceeds, by more than this factor, what
                            # the associated lights' radii give at its range (a robust straight line
                            # of log radius against log range, at least 6 lights) is two blobs
                            # merged, a hot spot into a beacon's, its centroid drawn aside: it is
                            # left out of the fit. On clutter seed 4 such blobs stood 0.5-2.8 px off
                            # with 1.7-3 times the area of their twin on the other row.
  refine_max_peer_spread_excess: 0.5  # default 0.5, 0 never. A light whose blob's second
                            # moments exceed, along some direction, those of another associated
                            # light at the same range (within 5 %) by more than this fraction of
                            # that light's mean variance (plus 0.1 px^2) is two blobs merged:
                            # beacons of one power at one range give one blob, and a hot spot draws
                            # it out towards itself. Only peers of at least 1.5 px^2 judge (a small
                            # blob's moments swing with its sub-pixel phase). On clutter seed 4 one
                            # hot spot 1.5 px into the nearest beacon's blob grew its radius 1.2
                            # times its twin's but put 5.5 px^2 on the diagonal. 10 seeds of
                            # clutter: the 10 m band within 0.10 m on 6 (3 without); of the five
                            # seeds failing without, 0.5 brought three within, 0.25 and 1.0 two.
  refine_outlier_probability: 0.2  # default 0.2, 0 never. Far out (every associated beacon within
                            # 3x the nearest one's range, at least 7 of them) a light whose residual
                            # stands out of the other lights' scatter (an F test of the fit without
                            # it, over all the beacons at once) with a probability below this is not
                            # its beacon's: a hot spot merged into the blob. It is dropped and the fit
                            # redone, up to 3 a frame. On clutter seed 9 one light 0.7 px off held the
                            # fix 9 m along the line of sight for seconds, where the lights scatter by
                            # 0.05 px and centroid_sigma_px leaves 0.3. 0.2: clutter's worst
                            # convergence 7 of 10 seeds within 5 s (4 without; 0.05: 6). A dropped
                            # light stays out of the next frames' fits until its residual is within
                            # the others' typical scatter (a hot spot stays merged for seconds).
  refine_prior_inflation: 16.0   # default 16. Scale of the particle covariance used as its prior
                            # (16: its sigmas doubled twice). Right after acquisition the cloud
                            # lags along the runway while its spread has already shrunk; at 4 it
                            # held the fix 4-9 m behind at 300 m with a 1-2 m sigma for 3 s (seed 3
                            # of the fault scenarios). 16: 45 of 60 fault seeds pass (41 at 4),
                            # crosswind's worst convergence 11.6 s (16.7), roll unchanged.
  smooth_position: true     # default true. Publish a constant-velocity Kalman filter over the
                            # refined positions: far out it averages the single-frame noise of the
                            # along-runway position. It keeps its own velocity (the cloud's only
                            # starts it: moved by the cloud's, biased by metres per second for
                            # seconds, it drifted 6 m at 700 m on default seed 7).
  smoother_acceleration_noise_m2ps3: 3.0   # default 3 (m/s^2)^2/Hz. White acceleration its velocity
                            # may take up (gusts, flare, braking); larger follows faster, averages
                            # less. 1 held the 100 m band's RMS at 5 cm (3.7 at 3), 10 held the
                            # 500 m band's worst at 0.54 m (0.48 at 3) on four bags.
  smoother_measured_acceleration_noise_m2ps3: 0.1  # default 0.1 (m/s^2)^2/Hz. The same when the IMU
                            # gives its acceleration (linear_acceleration_covariance[0] != -1): the
                            # prediction integrates it, rotated by the fix's attitude, and this only
                            # covers its error (bias, gravity tilted in by the attitude's error).
                            # On 10 seeds of five scenarios (accelerometer bias 0.1 m/s^2): 0.1 held
                            # the worst 10 m band at 0.093 m, 0.3 at 0.101, 1.0 at 0.109.
  smoother_diffusion_m2ps: 0.05  # default 0.05 m^2/s. Random walk of its position on top.

# --- Integrity (~status integrity_* fields; see README "Integrity") ----------------------------
integrity:
  confidence: 0.999         # default 0.999. The protection levels bound the position error with
                            # this probability when the measurements are fault-free.
  false_alarm_probability: 0.001   # default 0.001. Of the chi-square test on the residuals.
  residual_sigma_px: 0.8    # default 0.8 px. Expected reprojection residual per image axis of a
                            # matched beacon, fault-free (centroid noise plus model errors; 0.5
                            # alarmed on 20 % of the default scenario's fault-free frames).
  min_matched_fraction: 0.6 # default 0.6 of the visible beacons matched for integrity.
  min_matched: 4            # default 4 (at least 4). Fewer matched beacons: no integrity.
  covariance_inflation: 1.5 # default 1.5. Scale on the pose covariance's sigmas in the levels
                            # (the vertical sigma is optimistic: 93 % of frames within 3 sigma).
  min_tracking_s: 5.0       # default 5 s. No integrity until TRACKING has held this long: a lock
                            # on the rows shifted by one beacon spacing fits frame by frame.

# --- Layout aliases (README "Layout aliases") ---------------------------------------------------
# Evenly spaced rows look the same from one spacing further on: only the rows' ends tell the two
# poses apart, and with the end beacons dead nothing does. The ground points where the estimate
# and each shift that maps most beacons onto beacons put beacons are looked at on every tracked
# frame and found lit or dark; the aliases that these points do not rule out (the heaviest, until
# the others weigh at most 1 - integrity/confidence together) widen the published covariance by
# their whole shift and withhold integrity (ALIAS_NOT_RULED_OUT). The estimate itself stays where
# the filter has it.
alias:
  enabled: true             # default true. false: no aliases watched (a layout without them
                            # has none to watch anyway).
  overlap_tolerance_m: 1.0  # default 1 m. Beacons this close coincide under a shift (survey error).
  min_overlap_fraction: 0.5 # default 0.5. A shift is an alias when it maps at least this fraction
                            # of the beacons (and at least 3) onto beacons.
  max_aliases: 8            # default 8 (0 to 100). The most overlapping shifts are watched
                            # (16 beacons in two rows: +-1, +-2, +-3 spacings and the swap of the
                            # rows, which maps half of them: with 6 the swap was left out, and
                            # crosswind_strong seed 1, its runway at the edge of the view, tracked
                            # the other row 24 m aside with 5 % of its frames within 3 sigma).
  resolution_px: 4.5        # default 4.5 px. A ground point closer than this in the image to a
                            # nearer one is not looked at: far down the rows their lights merge.
  min_looks: 5              # default 5 frames. A point counts once it has been looked at this
                            # often; lit when a light was within filter/match_radius_px in at
                            # least half of its looks (a glint lives a frame or two).
  dead_beacon_probability: 0.01   # default 0.01 (up to 0.5). Prior that a beacon is dark. Raise it
                            # where beacons are known to fail: a dark point then weighs less
                            # against a pose that puts a beacon there.
  dead_beacon_prior_weight: 100.0 # default 100 ground points (0.01 to 1e6). The rate of dark beacons
                            # is not taken as known: each pose is weighed with it integrated out
                            # (a Beta prior of mean dead_beacon_probability, worth this many
                            # points), so a pose whose own beacons are often dark (30 % of them
                            # failed) does not rule out an alias that needs two more dark ones.
                            # Large: the rate is taken as exactly dead_beacon_probability. At 20,
                            # one dead beacon of 16 already kept the one-spacing alias above the
                            # integrity risk (integrity available 22 % instead of 91 %).
  false_light_probability: 0.01   # default 0.01 (up to 0.5). Prior of a steady light (a hot spot)
                            # at a point where no beacon is. With both at 0.01 the one-spacing
                            # aliases of a fully lit layout keep 2e-4 (two points each).

# --- Inputs and time ---------------------------------------------------------------------------
camera_tf_wait_s: 2.0       # default 2 s (message time). How long to wait for tf base_frame ->
                            # camera frame before using camera_fallback. Also the grace after
                            # start (or a time-jump reset) in which inputs without tf or images
                            # before the first IMU sample are ignored, not reported.
# Fallback camera extrinsics, used only when tf has no base_frame -> camera frame transform after
# camera_tf_wait_s. Default: unset (frames are dropped until tf has it). Both or neither; the pose
# of the camera's optical frame in base_frame, rpy as static_transform_publisher's (fixed axes,
# degrees). A forward camera's optical frame is rpy_deg [-90, 0, -90].
# camera_fallback:
#   xyz: [0.5, 0.0, -0.1]
#   rpy_deg: [-90.0, 0.0, -90.0]
max_future_s: 0.5           # default 0.5 s. Images stamped further ahead of the newest stamp
                            # of any input are rejected as "far ahead" (a clock problem).
time_jump_s: 1.0            # default 1 s. Any input stamped this far behind the newest one
                            # (a looping bag) resets the estimator to the prior.
camera_info_warn_s: 3.0     # default 3 s. Images without camera_info this long: warning.

# --- Output ---------------------------------------------------------------------------------
particles_rate_hz: 5.0      # default 5 Hz. Cap on ~particles; 0 publishes every frame.

# --- Exposure control (published on ~exposure_command, std_msgs/Float64) -----------------------
# The paper's law: as many saturated pixels as possible, no saturated connected component of a
# light larger than a small area; limits that follow the estimated distance. Works on ln(exposure).
exposure:
  enabled: true             # default true. Publish ~exposure_command on every processed frame.
  initial: 1.0              # default 1. Command before the first frame, and after a reset.
  min: 0.001                # default 0.001. The camera's relative exposure range ...
  max: 5.0                  # default 5. ... (keep the sky background below full scale).
  # While TRACKING the command stays in [band_min, band_max]_at_reference * (d / reference)^2,
  # d the estimated distance to the landing point floored at min_distance_m (a beacon's signal
  # falls as 1/d^2), intersected with [min, max].
  reference_distance_m: 1000.0   # default 1000 m.
  band_min_at_reference: 0.2     # default 0.2. Lower limit at the reference distance.
  band_max_at_reference: 20.0    # default 20. Upper limit at the reference distance.
  min_distance_m: 100.0          # default 100 m. Beacons in view are rarely nearer than this.
  # Blob limit: the largest saturated component of a detected light, log-linear in d between
  # the far value (d >= far_distance_m) and the near value (d <= near_distance_m); close up the
  # emitters are resolved discs, yet a bloom that merges beacons must be stopped.
  far_max_blob_area_px: 6.0      # default 6 px.
  near_max_blob_area_px: 30.0    # default 30 px.
  far_distance_m: 800.0          # default 800 m.
  near_distance_m: 100.0         # default 100 m.
  target_blob_fraction: 0.6      # default 0.6. The law aims at this fraction of the blob limit.
  blob_area_per_log_exposure_px: 3.0   # default 3 px: saturated area gained per e-fold of
                                 # exposure (2 pi sigma^2 of the PSF; blooming adds to it).
  blob_deadband_px: 1.0          # default 1 px. No step while the largest blob is this close to
                                 # the target: areas come in whole pixels, the command would dither.
  unsaturated_target_peak: 1.5   # default 1.5 full scales. With no light saturated, the
                                 # brightest is driven towards this (just past saturation).
  gain: 0.5                      # default 0.5, in (0, 1]. Fraction of the error corrected per frame.
  max_step_up: 0.15              # default 0.15: ln(exposure) per frame, at most (+16 %).
  max_step_down: 0.5             # default 0.5: ln(exposure) per frame, at most (-39 %); faster
                                 # than up because a beacon's signal grows as 1/d^2 close in.
  search_after_frames: 10        # default 10 frames without any light, then search: sweep ...
  search_step: 0.1               # default 0.1: ... ln(exposure) per frame between the limits.

# Approach guidance on ~guidance (beacon_landing/ApproachGuidance).
guidance:
  glide_slope_deg: 3.0      # default 3 deg, in (0, 15]. Slope of the glide path.
  aim_point_x_m: 0.0        # default 0 m. Where the glide path meets the ground, on the
                            # centreline (runway x; 0 is the landing point).
  localizer_x_m: 1000.0     # default 1000 m, beyond aim_point_x_m. Virtual localizer antenna on
                            # the centreline for the angular lateral deviation.
  min_angular_range_m: 30.0 # default 30 m. Closer to the aim point (or past it) the angular
                            # deviations are not reported (angular_valid false), as they diverge.

# --- Diagnostics (/diagnostics through diagnostic_updater) ----------------------------------
diagnostics:
  hardware_id: none         # default "none". Reported as the hardware id (e.g. the camera's serial).
  # Expected input rates, Hz: outside [min, max] the input's task is WARN (diagnostic_updater's
  # FrequencyStatus with 10 % tolerance; no messages at all is ERROR).
  camera_min_hz: 15.0       # default 15 Hz
  camera_max_hz: 60.0       # default 60 Hz
  imu_min_hz: 50.0          # default 50 Hz
  imu_max_hz: 1000.0        # default 1000 Hz
  altimeter_min_hz: 5.0     # default 5 Hz
  altimeter_max_hz: 100.0   # default 100 Hz
  magnetometer_min_hz: 5.0  # default 5 Hz
  magnetometer_max_hz: 200.0  # default 200 Hz
  # now - header.stamp of every input message outside [min, max] s: WARN (clock or queueing).
  min_stamp_delay_s: -0.05  # default -0.05 s (a stamp slightly in the future is clock jitter)
  max_stamp_delay_s: 0.25   # default 0.25 s
  position_sigma_warn_m: 5.0    # default 5 m. Position sigma (sqrt of the trace) above: WARN.
  position_sigma_error_m: 25.0  # default 25 m, at least the warn level. Above: ERROR.
