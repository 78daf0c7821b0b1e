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
  int max_detections = 64;           // detector/max_detections: strongest kept per frame
  double min_separation_px = 3.0;    // detector/min_separation_px: closer peaks are one light
  int max_blob_area_px = 400;        // detector/max_blob_area_px: centroid region cap per light
};

struct FilterConfig {
  int particle_count = 2000;          // filter/particle_count
  double robust_p_px = 2.0;           // filter/robust_p_px: the paper's P, distance scale in pixels
  double robust_q = 1.0;              // filter/robust_q: the paper's q (1 saturates at 1)
  double likelihood_gain = 1.0;       // filter/likelihood_gain: log-weight per unit of robust cost
  double resample_ess_ratio = 0.5;    // filter/resample_ess_ratio: resample when ESS < ratio * N
  double yaw_noise_deg = 0.05;        // filter/yaw_noise_deg: per frame, added to the IMU yaw change
  double position_noise_m = 0.05;     // filter/position_noise_m: per sqrt(second)
  double track_noise_deg = 0.5;       // filter/track_noise_deg: movement azimuth random walk per sqrt(s)
  double climb_noise_deg = 0.3;       // filter/climb_noise_deg: movement pitch random walk per sqrt(s)
  double speed_noise_mps = 0.5;       // filter/speed_noise_mps: speed random walk per sqrt(s)
  double initial_speed_mps = 25.0;    // filter/initial_speed_mps: prior mean ground speed
  double initial_speed_sigma_mps = 5.0;
  double initial_climb_deg = -3.0;    // filter/initial_climb_deg: prior flight-path angle
  double initial_climb_sigma_deg = 2.0;
  double initial_track_sigma_deg = 10.0;  // around the prior yaw (crab angle unknown)
  double altimeter_sigma_m = 0.3;     // filter/altimeter_sigma_m
  double altimeter_outlier_ratio = 0.1;  // filter/altimeter_outlier_ratio: mixture weight of outliers
  double heading_sigma_deg = 5.0;     // filter/heading_sigma_deg: magnetometer heading likelihood
  double lost_timeout_s = 1.0;        // filter/lost_timeout_s: no usable beacons this long -> LOST
  double min_matched_ratio = 0.5;     // filter/min_matched_ratio: of visible beacons, to call a frame usable
  double match_radius_px = 4.0;       // filter/match_radius_px: a beacon within this of a light is matched
  double lost_spread_growth = 2.0;    // filter/lost_spread_growth: re-seed spread, multiple of the last sigma
  double imu_timeout_s = 1.0;         // filter/imu_timeout_s: coast without IMU this long, then LOST
};

/*! The INS prior: where the approach starts, in the runway frame. */
struct PriorConfig {
  double x = -1000.0, y = 0.0, z = 52.0, yaw_rad = 0.0;  // initial_pose/{x,y,z,yaw_deg}
  double sigma_xy = 100.0, sigma_z = 10.0, sigma_yaw_rad = 0.087;  // initial_sigma/{xy,z,yaw_deg}
};

struct EstimatorConfig {
  RunwayModel runway;                  // runway/azimuth_deg, runway/beacons
  double magnetic_declination_rad = 0.0;  // magnetic_declination_deg, east positive
  DetectorConfig detector;
  FilterConfig filter;
  PriorConfig prior;
  unsigned random_seed = 1;            // random_seed: 0 seeds from the clock

  /*! False with the name of the first parameter that is out of range. */
  bool validate(std::string* error) const;
};

}  // namespace beacon_landing
