#include "beacon_landing/core/estimator_config.hpp"

#include <cmath>
#include <sstream>

#include "beacon_landing/core/particle_set.hpp"

namespace beacon_landing {

namespace {

/*! Collects the first violation; later checks are no-ops once one failed. */
class RangeChecker {
 public:
  void inRange(const char* name, double value, double lo, double hi) {
    if (!error_.empty()) return;
    if (!std::isfinite(value) || value < lo || value > hi) {
      std::ostringstream s;
      s << name << " = " << value << " is outside [" << lo << ", " << hi << "]";
      error_ = s.str();
    }
  }
  void positive(const char* name, double value) {
    if (!error_.empty()) return;
    if (!std::isfinite(value) || !(value > 0.0)) {
      std::ostringstream s;
      s << name << " = " << value << " must be a finite positive number";
      error_ = s.str();
    }
  }
  void finite(const char* name, double value) {
    if (!error_.empty()) return;
    if (!std::isfinite(value)) error_ = std::string(name) + " is not finite";
  }
  const std::string& error() const { return error_; }

 private:
  std::string error_;
};

}  // namespace

bool EstimatorConfig::validate(std::string* error) const {
  std::string runway_error;
  if (!runway.validate(&runway_error)) {
    *error = "runway/beacons: " + runway_error;
    return false;
  }
  RangeChecker c;
  c.inRange("magnetic_declination_deg", magnetic_declination_rad * 57.29577951308232, -180.0, 180.0);

  c.inRange("detector/k_sigma", detector.k_sigma, 0.5, 50.0);
  c.inRange("detector/window_px", detector.window_px, 6, 512);
  c.inRange("detector/min_contrast", detector.min_contrast, 0.0, 1.0);
  c.inRange("detector/min_support", detector.min_support, 0.0, 4.0);
  c.inRange("detector/max_detections", detector.max_detections, 1, 4096);
  c.inRange("detector/min_separation_px", detector.min_separation_px, 0.0, 100.0);
  c.inRange("detector/max_blob_area_px", detector.max_blob_area_px, 1, 1 << 20);
  c.inRange("detector/significant_bits", detector.significant_bits, 0, 16);
  if (c.error().empty() && detector.significant_bits > 0 && detector.significant_bits < 8) {
    *error = "detector/significant_bits must be 0 or between 8 and 16";
    return false;
  }

  c.inRange("filter/particle_count", filter.particle_count, 10, 2000000);
  c.positive("filter/robust_p_px", filter.robust_p_px);
  c.inRange("filter/robust_q", filter.robust_q, 0.1, 4.0);
  c.positive("filter/acquisition_p_px", filter.acquisition_p_px);
  c.inRange("filter/max_distance_px", filter.max_distance_px, 1.0, 1000.0);
  c.inRange("filter/unexplained_light_cost", filter.unexplained_light_cost, 0.0, 100.0);
  c.positive("filter/likelihood_gain", filter.likelihood_gain);
  c.inRange("filter/resample_ess_ratio", filter.resample_ess_ratio, 0.0, 1.0);
  c.inRange("filter/acquisition_min_ess_ratio", filter.acquisition_min_ess_ratio, 0.0, 1.0);
  c.inRange("filter/injection_ratio", filter.injection_ratio, 0.0, 0.5);
  c.inRange("filter/refinement_injection_ratio", filter.refinement_injection_ratio, 0.0, 0.5);
  c.inRange("filter/injection_span_m", filter.injection_span_m, 0.0, 10000.0);
  c.inRange("filter/injection_confirm_s", filter.injection_confirm_s, 0.0, 1000.0);
  c.inRange("filter/hypothesis_ratio", filter.hypothesis_ratio, 0.0, 1.0);
  c.inRange("filter/roughening", filter.roughening, 0.0, 10.0);
  c.inRange("filter/yaw_noise_deg", filter.yaw_noise_deg, 0.0, 90.0);
  c.inRange("filter/position_noise_m", filter.position_noise_m, 0.0, 100.0);
  c.inRange("filter/track_noise_deg", filter.track_noise_deg, 0.0, 90.0);
  c.inRange("filter/climb_noise_deg", filter.climb_noise_deg, 0.0, 90.0);
  c.inRange("filter/speed_noise_mps", filter.speed_noise_mps, 0.0, 100.0);
  c.inRange("filter/initial_speed_mps", filter.initial_speed_mps, 0.0, 200.0);
  c.inRange("filter/initial_speed_sigma_mps", filter.initial_speed_sigma_mps, 0.0, 100.0);
  c.inRange("filter/initial_climb_deg", filter.initial_climb_deg, -30.0, 30.0);
  c.inRange("filter/initial_climb_sigma_deg", filter.initial_climb_sigma_deg, 0.0, 30.0);
  c.inRange("filter/initial_track_deg", filter.initial_track_deg, -180.0, 180.0);
  c.inRange("filter/initial_track_sigma_deg", filter.initial_track_sigma_deg, 0.0, 90.0);
  c.positive("filter/altimeter_sigma_m", filter.altimeter_sigma_m);
  c.inRange("filter/altimeter_outlier_ratio", filter.altimeter_outlier_ratio, 0.0, 1.0);
  c.inRange("filter/altimeter_max_age_s", filter.altimeter_max_age_s, 0.0, 10.0);
  c.positive("filter/heading_sigma_deg", filter.heading_sigma_deg);
  c.inRange("filter/heading_max_age_s", filter.heading_max_age_s, 0.0, 10.0);
  c.positive("filter/lost_timeout_s", filter.lost_timeout_s);
  c.inRange("filter/min_matched_beacons", filter.min_matched_beacons, 1, 1000);
  c.inRange("filter/min_matched_ratio", filter.min_matched_ratio, 0.0, 1.0);
  c.positive("filter/prior_gate_sigmas", filter.prior_gate_sigmas);
  c.positive("filter/match_radius_px", filter.match_radius_px);
  c.inRange("filter/mode_radius_m", filter.mode_radius_m, 0.0, 100000.0);
  c.inRange("filter/min_mode_mass", filter.min_mode_mass, 0.0, 1.0);
  c.inRange("filter/acquire_frames", filter.acquire_frames, 1, 1000);
  c.inRange("filter/reseed_frames", filter.reseed_frames, 1, 10000);
  c.inRange("filter/lost_spread_growth", filter.lost_spread_growth, 1.0, 100.0);
  c.positive("filter/imu_timeout_s", filter.imu_timeout_s);
  c.inRange("filter/attitude_sigma_deg", filter.attitude_sigma_deg, 0.001, 20.0);
  c.inRange("filter/attitude_offset_time_constant_s", filter.attitude_offset_time_constant_s, 0.1, 1e6);
  c.inRange("filter/max_attitude_offset_deg", filter.max_attitude_offset_deg, 0.001, radToDeg(kMaxAttitudeOffsetRad));
  c.positive("filter/centroid_sigma_px", filter.centroid_sigma_px);
  c.positive("filter/smoother_acceleration_noise_m2ps3", filter.smoother_acceleration_noise_m2ps3);
  c.positive("filter/smoother_diffusion_m2ps", filter.smoother_diffusion_m2ps);
  c.positive("filter/smoother_measured_acceleration_noise_m2ps3", filter.smoother_measured_acceleration_noise_m2ps3);
  c.inRange("filter/refine_prior_inflation", filter.refine_prior_inflation, 1.0, 1000.0);
  c.inRange("filter/refine_min_relative_amplitude", filter.refine_min_relative_amplitude, 0.0, 1.0);
  c.inRange("filter/refine_outlier_probability", filter.refine_outlier_probability, 0.0, 0.5);
  if (filter.refine_max_blob_growth != 0.0)
    c.inRange("filter/refine_max_blob_growth", filter.refine_max_blob_growth, 1.05, 10.0);
  if (filter.refine_max_peer_spread_excess != 0.0)
    c.inRange("filter/refine_max_peer_spread_excess", filter.refine_max_peer_spread_excess, 0.05, 100.0);
  c.inRange("filter/imu_max_extrapolation_s", filter.imu_max_extrapolation_s, 0.0, 1.0);

  c.inRange("integrity/confidence", integrity.confidence, 0.5, 1.0 - 1e-9);
  c.inRange("integrity/false_alarm_probability", integrity.false_alarm_probability, 1e-9, 0.5);
  c.positive("integrity/residual_sigma_px", integrity.residual_sigma_px);
  c.inRange("integrity/min_matched_fraction", integrity.min_matched_fraction, 0.0, 1.0);
  c.inRange("integrity/min_matched", integrity.min_matched, 4, 1000);
  c.inRange("integrity/covariance_inflation", integrity.covariance_inflation, 1.0, 1000.0);
  c.inRange("integrity/min_tracking_s", integrity.min_tracking_s, 0.0, 1000.0);

  c.inRange("alias/overlap_tolerance_m", alias.overlap_tolerance_m, 1e-3, 1000.0);
  c.inRange("alias/min_overlap_fraction", alias.min_overlap_fraction, 0.0, 1.0);
  c.inRange("alias/max_aliases", alias.max_aliases, 0, 100);
  c.inRange("alias/resolution_px", alias.resolution_px, 0.0, 1000.0);
  c.inRange("alias/min_looks", alias.min_looks, 1, 100000);
  c.inRange("alias/dead_beacon_probability", alias.dead_beacon_probability, 1e-9, 0.5);
  c.inRange("alias/dead_beacon_prior_weight", alias.dead_beacon_prior_weight, 0.01, 1e6);
  c.inRange("alias/false_light_probability", alias.false_light_probability, 1e-9, 0.5);

  c.finite("initial_pose/x", prior.x);
  c.finite("initial_pose/y", prior.y);
  c.finite("initial_pose/z", prior.z);
  c.finite("initial_pose/yaw_deg", prior.yaw_rad);
  c.positive("initial_sigma/xy", prior.sigma_xy);
  c.positive("initial_sigma/z", prior.sigma_z);
  c.positive("initial_sigma/yaw_deg", prior.sigma_yaw_rad);
  if (!c.error().empty()) {
    *error = c.error();
    return false;
  }
  return true;
}

}  // namespace beacon_landing
