#pragma once
/*! \file estimator_config.hpp
 *  Every tunable of the estimator core with its default. config/landing_estimator.yaml documents
 *  each one under the same name; validate() names the first bad one.
 */

#include <string>

#include "beacon_landing/core/runway_model.hpp"

namespace beacon_landing {

struct DetectorConfig {
  double k_sigma = 2.5;              // detector/k_sigma: peak above local mean, in local std devs
  int window_px = 48;                // detector/window_px: side of the local neighbourhood
  double min_contrast = 0.03;        // detector/min_contrast: peak above local mean, fraction of full scale
  double min_support = 0.3;          // detector/min_support: 4-neighbour excess over the peak's; rejects hot pixels
  int max_detections = 64;           // detector/max_detections: strongest kept per frame
  double min_separation_px = 3.0;    // detector/min_separation_px: closer peaks are one light
  int max_blob_area_px = 2500;       // detector/max_blob_area_px: centroid region cap per light
  int significant_bits = 0;          // detector/significant_bits: of mono16 data (e.g. 12); 0 = all 16
};

struct FilterConfig {
  int particle_count = 2000;          // filter/particle_count
  double robust_p_px = 1.0;           // filter/robust_p_px: the paper's P, distance scale in pixels
  double robust_q = 1.0;              // filter/robust_q: the paper's q (1: each beacon's cost saturates at 1)
  double acquisition_p_px = 8.0;      // filter/acquisition_p_px: wider P while acquiring (larger basin)
  double max_distance_px = 48.0;      // filter/max_distance_px: distances saturate here; unseen beacons cost this
  double unexplained_light_cost = 0.5;  // filter/unexplained_light_cost: per strong light no beacon explains
  double likelihood_gain = 1.0;       // filter/likelihood_gain: log-weight per unit of robust cost
  double resample_ess_ratio = 0.5;    // filter/resample_ess_ratio: resample when ESS < ratio * N
  double acquisition_min_ess_ratio = 0.2;  // filter/acquisition_min_ess_ratio: tempering keeps ESS above this while acquiring
  double injection_ratio = 0.01;      // filter/injection_ratio: fraction of particles probing along the runway per frame
  double injection_span_m = 150.0;    // filter/injection_span_m: half-width of those probes' jumps
  double injection_confirm_s = 3.0;   // filter/injection_confirm_s: probing goes on this long into TRACKING
  double refinement_injection_ratio = 0.02;  // filter/refinement_injection_ratio: fraction of particles drawn around the refined pose per frame
  double hypothesis_ratio = 0.2;      // filter/hypothesis_ratio: share of particles placed on two-light pose hypotheses while acquiring
  double roughening = 0.5;            // filter/roughening: jitter after resampling, fraction of spread * N^(-1/9)
  double yaw_noise_deg = 0.2;         // filter/yaw_noise_deg: per sqrt(second), added to the IMU yaw change
  double position_noise_m = 0.3;     // filter/position_noise_m: per sqrt(second)
  double track_noise_deg = 1.0;       // filter/track_noise_deg: movement azimuth random walk per sqrt(s)
  double climb_noise_deg = 0.5;       // filter/climb_noise_deg: movement pitch random walk per sqrt(s)
  double speed_noise_mps = 2.0;       // filter/speed_noise_mps: speed random walk per sqrt(s)
  double initial_speed_mps = 25.0;    // filter/initial_speed_mps: prior mean ground speed
  double initial_speed_sigma_mps = 3.0;   // filter/initial_speed_sigma_mps
  double initial_climb_deg = -3.0;    // filter/initial_climb_deg: prior flight-path angle (negative descends)
  double initial_climb_sigma_deg = 1.5;   // filter/initial_climb_sigma_deg
  double initial_track_deg = 0.0;     // filter/initial_track_deg: prior ground track, runway frame (0: along the runway)
  double initial_track_sigma_deg = 10.0;  // filter/initial_track_sigma_deg: its spread (intercept angle on final)
  double altimeter_sigma_m = 0.3;     // filter/altimeter_sigma_m
  double altimeter_outlier_ratio = 0.1;   // filter/altimeter_outlier_ratio: mixture weight of outliers
  double altimeter_max_age_s = 0.1;   // filter/altimeter_max_age_s: older readings are not used
  double heading_sigma_deg = 5.0;     // filter/heading_sigma_deg: magnetometer heading likelihood
  double heading_max_age_s = 0.2;     // filter/heading_max_age_s
  double lost_timeout_s = 1.0;        // filter/lost_timeout_s: no usable beacons this long -> LOST
  int min_matched_beacons = 3;        // filter/min_matched_beacons: fewer matched (or lights matched) -> not usable
  double min_matched_ratio = 0.5;     // filter/min_matched_ratio: of the nearest visible beacons, to call a frame usable
  double prior_gate_sigmas = 3.0;     // filter/prior_gate_sigmas: while initialising, a pose farther from the prior is not usable
  double match_radius_px = 3.0;       // filter/match_radius_px: a beacon within this of a light is matched
  double mode_radius_m = 40.0;        // filter/mode_radius_m: the estimate is the mean of the particles this close to the best
  double min_mode_mass = 0.8;         // filter/min_mode_mass: weight the mode must hold for a frame to be usable
  int acquire_frames = 5;             // filter/acquire_frames: usable frames in a row to declare TRACKING
  int reseed_frames = 10;             // filter/reseed_frames: poor frames in a row with beacons before re-seeding
  double lost_spread_growth = 2.0;    // filter/lost_spread_growth: re-seed spread, multiple of the last sigma
  double imu_timeout_s = 1.0;         // filter/imu_timeout_s: coast without IMU this long, then LOST
  bool refine = true;                 // filter/refine: Gauss-Newton polish of the estimate on the associated beacons
  double attitude_sigma_deg = 0.5;    // filter/attitude_sigma_deg: sigma of the IMU's roll/pitch error (a particle state)
  double attitude_offset_time_constant_s = 60.0;  // filter/attitude_offset_time_constant_s: its correlation time
  double max_attitude_offset_deg = 2.0;  // filter/max_attitude_offset_deg: no particle's roll/pitch offset goes beyond
  double centroid_sigma_px = 0.3;     // filter/centroid_sigma_px: detector centroid noise for the refinement
  bool smooth_position = true;        // filter/smooth_position: Kalman filter over the refined positions (position_smoother.hpp)
  double smoother_acceleration_noise_m2ps3 = 3.0;  // filter/smoother_acceleration_noise_m2ps3: white acceleration of its velocity
  double smoother_measured_acceleration_noise_m2ps3 = 0.1;  // filter/smoother_measured_acceleration_noise_m2ps3: the same, IMU-aided
  double smoother_diffusion_m2ps = 0.05;  // filter/smoother_diffusion_m2ps: its position random walk on top
  double refine_max_peer_spread_excess = 0.5;  // filter/refine_max_peer_spread_excess: a blob drawn out beyond a peer's at the same range by this fraction of its variance is left out (0: never)
  double refine_max_blob_growth = 1.25;  // filter/refine_max_blob_growth: close in, a blob this much larger than its range gives is left out (0: never)
  double refine_outlier_probability = 0.2;  // filter/refine_outlier_probability: far out, a light standing out of the others with less is dropped (0: never)
  double refine_min_relative_amplitude = 0.2;  // filter/refine_min_relative_amplitude: of the associated lights' median amplitude
  double refine_prior_inflation = 16.0;  // filter/refine_prior_inflation: PF covariance scale used as the refinement's prior
  double imu_max_extrapolation_s = 0.1;  // filter/imu_max_extrapolation_s: image ahead of the newest IMU sample
};

/*! The per-frame consistency check and protection levels (integrity_monitor.hpp). */
struct IntegrityConfig {
  double confidence = 0.999;          // integrity/confidence: probability that the error lies within the protection levels
  double false_alarm_probability = 0.001;  // integrity/false_alarm_probability: of the residual chi-square test
  double residual_sigma_px = 0.8;     // integrity/residual_sigma_px: expected reprojection residual per axis, fault-free
  double min_matched_fraction = 0.6;  // integrity/min_matched_fraction: of visible beacons matched, for integrity
  int min_matched = 4;                // integrity/min_matched: beacons matched (at least 4: a 6-DoF fit needs redundancy)
  double covariance_inflation = 1.5;  // integrity/covariance_inflation: scale on the pose covariance's sigmas
  double min_tracking_s = 5.0;        // integrity/min_tracking_s: no integrity until the lock has held this long
};

/*! The watch on the layout's aliases (alias_monitor.hpp). */
struct AliasConfig {
  bool enabled = true;                 // alias/enabled
  double overlap_tolerance_m = 1.0;    // alias/overlap_tolerance_m: beacons this close coincide under a shift
  double min_overlap_fraction = 0.5;   // alias/min_overlap_fraction: of the beacons a shift must map onto beacons
  int max_aliases = 8;                 // alias/max_aliases: the most overlapping shifts watched
  double resolution_px = 4.5;          // alias/resolution_px: a ground point this close to a nearer one is not looked at
  int min_looks = 5;                   // alias/min_looks: frames a point is looked at before it counts
  double dead_beacon_probability = 0.01;  // alias/dead_beacon_probability: of a beacon being dark (prior mean)
  double dead_beacon_prior_weight = 100.0;  // alias/dead_beacon_prior_weight: ground points the prior is worth
  double false_light_probability = 0.01;  // alias/false_light_probability: of a steady light where no beacon is
};

/*! The INS prior: where the approach starts, in the runway frame. */
struct PriorConfig {
  double x = -1000.0, y = 0.0, z = 52.0, yaw_rad = 0.0;  // initial_pose/{x,y,z,yaw_deg}
  double sigma_xy = 100.0, sigma_z = 10.0, sigma_yaw_rad = 5.0 * 3.14159265358979323846 / 180.0;  // initial_sigma/{xy,z,yaw_deg}
};

struct EstimatorConfig {
  RunwayModel runway;                  // runway/azimuth_deg, runway/beacons
  double magnetic_declination_rad = 0.0;  // magnetic_declination_deg, east positive
  DetectorConfig detector;
  FilterConfig filter;
  PriorConfig prior;
  IntegrityConfig integrity;
  AliasConfig alias;
  unsigned random_seed = 1;            // random_seed: 0 seeds from the clock

  /*! False with the name of the first parameter that is out of range. */
  bool validate(std::string* error) const;
};

}  // namespace beacon_landing
