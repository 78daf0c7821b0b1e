#include "beacon_landing/params/config_loader.hpp"

#include <cmath>
#include <sstream>

#include "beacon_landing/core/geometry.hpp"

namespace beacon_landing {

namespace {

std::string formatNumber(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

/*! Reads keys one after another; the first problem is kept in *error and later reads do nothing,
 *  so a loading function reads straight through and checks ok() once at the end. */
class KeyLoader {
 public:
  KeyLoader(const ParameterReader& reader, std::string* error) : reader_(reader), error_(error) {}

  bool ok() const { return ok_; }

  void fail(const std::string& key, const std::string& problem) {
    if (!ok_) return;
    ok_ = false;
    *error_ = "parameter " + reader_.describe(key) + ": " + problem;
  }

  void number(const std::string& key, double* value) {
    double read = *value;
    if (check(key, reader_.getDouble(key, &read), "a number") && !std::isfinite(read)) {
      fail(key, "must be finite, got " + formatNumber(read));
      return;
    }
    *value = read;
  }

  /*! A parameter given in degrees, stored in radians. */
  void degrees(const std::string& key, double* radians) {
    double deg = radToDeg(*radians);
    number(key, &deg);
    if (ok_) *radians = degToRad(deg);
  }

  void integer(const std::string& key, int* value) { check(key, reader_.getInt(key, value), "an integer"); }
  void flag(const std::string& key, bool* value) { check(key, reader_.getBool(key, value), "true or false"); }
  void text(const std::string& key, std::string* value) {
    check(key, reader_.getString(key, value), "a string");
  }

  /*! A list of three finite numbers; returns whether the key was given. */
  bool vector3(const std::string& key, Eigen::Vector3d* value) {
    std::vector<double> list;
    if (!check(key, reader_.getDoubleList(key, &list), "a list of 3 numbers")) return false;
    if (list.size() != 3) {
      fail(key, "expected a list of 3 numbers, got " + std::to_string(list.size()));
      return false;
    }
    *value = Eigen::Vector3d(list[0], list[1], list[2]);
    if (!value->allFinite()) fail(key, "must be finite");
    return true;
  }

  /*! A list of [x, y] pairs; returns whether the key was given. */
  bool points2(const std::string& key, std::vector<Eigen::Vector2d>* points) {
    std::vector<std::array<double, 2>> pairs;
    if (!check(key, reader_.getDoublePairs(key, &pairs), "a list of [x, y] pairs")) return false;
    points->clear();
    for (const auto& pair : pairs) points->emplace_back(pair[0], pair[1]);
    return true;
  }

  void atLeast(const std::string& key, double value, double minimum) {
    if (ok_ && !(value >= minimum))
      fail(key, "must be at least " + formatNumber(minimum) + ", got " + formatNumber(value));
  }
  void positive(const std::string& key, double value) {
    if (ok_ && !(value > 0.0)) fail(key, "must be positive, got " + formatNumber(value));
  }

 private:
  /*! True when the key was read; a wrong type is an error, an absent key keeps the default. */
  bool check(const std::string& key, ParamStatus status, const std::string& expected) {
    if (!ok_) return false;
    if (status == ParamStatus::kWrongType) fail(key, "expected " + expected);
    return status == ParamStatus::kOk;
  }

  const ParameterReader& reader_;
  std::string* error_;
  bool ok_ = true;
};

void loadDetector(KeyLoader& keys, DetectorConfig* c) {
  keys.number("detector/k_sigma", &c->k_sigma);
  keys.integer("detector/window_px", &c->window_px);
  keys.number("detector/min_contrast", &c->min_contrast);
  keys.number("detector/min_support", &c->min_support);
  keys.integer("detector/max_detections", &c->max_detections);
  keys.number("detector/min_separation_px", &c->min_separation_px);
  keys.integer("detector/max_blob_area_px", &c->max_blob_area_px);
  keys.integer("detector/significant_bits", &c->significant_bits);
}

void loadFilter(KeyLoader& keys, FilterConfig* c) {
  keys.integer("filter/particle_count", &c->particle_count);
  keys.number("filter/robust_p_px", &c->robust_p_px);
  keys.number("filter/robust_q", &c->robust_q);
  keys.number("filter/acquisition_p_px", &c->acquisition_p_px);
  keys.number("filter/max_distance_px", &c->max_distance_px);
  keys.number("filter/unexplained_light_cost", &c->unexplained_light_cost);
  keys.number("filter/likelihood_gain", &c->likelihood_gain);
  keys.number("filter/resample_ess_ratio", &c->resample_ess_ratio);
  keys.number("filter/acquisition_min_ess_ratio", &c->acquisition_min_ess_ratio);
  keys.number("filter/injection_ratio", &c->injection_ratio);
  keys.number("filter/refinement_injection_ratio", &c->refinement_injection_ratio);
  keys.number("filter/injection_span_m", &c->injection_span_m);
  keys.number("filter/injection_confirm_s", &c->injection_confirm_s);
  keys.number("filter/hypothesis_ratio", &c->hypothesis_ratio);
  keys.number("filter/roughening", &c->roughening);
  keys.number("filter/yaw_noise_deg", &c->yaw_noise_deg);
  keys.number("filter/position_noise_m", &c->position_noise_m);
  keys.number("filter/track_noise_deg", &c->track_noise_deg);
  keys.number("filter/climb_noise_deg", &c->climb_noise_deg);
  keys.number("filter/speed_noise_mps", &c->speed_noise_mps);
  keys.number("filter/initial_speed_mps", &c->initial_speed_mps);
  keys.number("filter/initial_speed_sigma_mps", &c->initial_speed_sigma_mps);
  keys.number("filter/initial_climb_deg", &c->initial_climb_deg);
  keys.number("filter/initial_climb_sigma_deg", &c->initial_climb_sigma_deg);
  keys.number("filter/initial_track_deg", &c->initial_track_deg);
  keys.number("filter/initial_track_sigma_deg", &c->initial_track_sigma_deg);
  keys.number("filter/altimeter_sigma_m", &c->altimeter_sigma_m);
  keys.number("filter/altimeter_outlier_ratio", &c->altimeter_outlier_ratio);
  keys.number("filter/altimeter_max_age_s", &c->altimeter_max_age_s);
  keys.number("filter/heading_sigma_deg", &c->heading_sigma_deg);
  keys.number("filter/heading_max_age_s", &c->heading_max_age_s);
  keys.number("filter/lost_timeout_s", &c->lost_timeout_s);
  keys.integer("filter/min_matched_beacons", &c->min_matched_beacons);
  keys.number("filter/min_matched_ratio", &c->min_matched_ratio);
  keys.number("filter/prior_gate_sigmas", &c->prior_gate_sigmas);
  keys.number("filter/match_radius_px", &c->match_radius_px);
  keys.number("filter/mode_radius_m", &c->mode_radius_m);
  keys.number("filter/min_mode_mass", &c->min_mode_mass);
  keys.integer("filter/acquire_frames", &c->acquire_frames);
  keys.integer("filter/reseed_frames", &c->reseed_frames);
  keys.number("filter/lost_spread_growth", &c->lost_spread_growth);
  keys.number("filter/imu_timeout_s", &c->imu_timeout_s);
  keys.flag("filter/refine", &c->refine);
  keys.number("filter/attitude_sigma_deg", &c->attitude_sigma_deg);
  keys.number("filter/attitude_offset_time_constant_s", &c->attitude_offset_time_constant_s);
  keys.number("filter/max_attitude_offset_deg", &c->max_attitude_offset_deg);
  keys.number("filter/centroid_sigma_px", &c->centroid_sigma_px);
  keys.number("filter/refine_prior_inflation", &c->refine_prior_inflation);
  keys.number("filter/refine_min_relative_amplitude", &c->refine_min_relative_amplitude);
  keys.number("filter/refine_outlier_probability", &c->refine_outlier_probability);
  keys.number("filter/refine_max_blob_growth", &c->refine_max_blob_growth);
  keys.number("filter/refine_max_peer_spread_excess", &c->refine_max_peer_spread_excess);
  keys.flag("filter/smooth_position", &c->smooth_position);
  keys.number("filter/smoother_acceleration_noise_m2ps3", &c->smoother_acceleration_noise_m2ps3);
  keys.number("filter/smoother_diffusion_m2ps", &c->smoother_diffusion_m2ps);
  keys.number("filter/smoother_measured_acceleration_noise_m2ps3", &c->smoother_measured_acceleration_noise_m2ps3);
  keys.number("filter/imu_max_extrapolation_s", &c->imu_max_extrapolation_s);
}

void loadIntegrity(KeyLoader& keys, IntegrityConfig* c) {
  keys.number("integrity/confidence", &c->confidence);
  keys.number("integrity/false_alarm_probability", &c->false_alarm_probability);
  keys.number("integrity/residual_sigma_px", &c->residual_sigma_px);
  keys.number("integrity/min_matched_fraction", &c->min_matched_fraction);
  keys.integer("integrity/min_matched", &c->min_matched);
  keys.number("integrity/covariance_inflation", &c->covariance_inflation);
  keys.number("integrity/min_tracking_s", &c->min_tracking_s);
}

void loadAlias(KeyLoader& keys, AliasConfig* c) {
  keys.flag("alias/enabled", &c->enabled);
  keys.number("alias/overlap_tolerance_m", &c->overlap_tolerance_m);
  keys.number("alias/min_overlap_fraction", &c->min_overlap_fraction);
  keys.integer("alias/max_aliases", &c->max_aliases);
  keys.number("alias/resolution_px", &c->resolution_px);
  keys.integer("alias/min_looks", &c->min_looks);
  keys.number("alias/dead_beacon_probability", &c->dead_beacon_probability);
  keys.number("alias/dead_beacon_prior_weight", &c->dead_beacon_prior_weight);
  keys.number("alias/false_light_probability", &c->false_light_probability);
}

void loadRateRange(KeyLoader& keys, const std::string& input, RateRange* range) {
  const std::string min_key = "diagnostics/" + input + "_min_hz", max_key = "diagnostics/" + input + "_max_hz";
  keys.number(min_key, &range->min_hz);
  keys.atLeast(min_key, range->min_hz, 0.0);
  keys.number(max_key, &range->max_hz);
  keys.atLeast(max_key, range->max_hz, range->min_hz);
}

void loadDiagnostics(KeyLoader& keys, DiagnosticsOptions* d) {
  keys.text("diagnostics/hardware_id", &d->hardware_id);
  loadRateRange(keys, "camera", &d->camera);
  loadRateRange(keys, "imu", &d->imu);
  loadRateRange(keys, "altimeter", &d->altimeter);
  loadRateRange(keys, "magnetometer", &d->magnetometer);
  keys.number("diagnostics/min_stamp_delay_s", &d->min_stamp_delay_s);
  keys.number("diagnostics/max_stamp_delay_s", &d->max_stamp_delay_s);
  keys.atLeast("diagnostics/max_stamp_delay_s", d->max_stamp_delay_s, d->min_stamp_delay_s);
  keys.number("diagnostics/position_sigma_warn_m", &d->position_sigma_warn_m);
  keys.positive("diagnostics/position_sigma_warn_m", d->position_sigma_warn_m);
  keys.number("diagnostics/position_sigma_error_m", &d->position_sigma_error_m);
  keys.atLeast("diagnostics/position_sigma_error_m", d->position_sigma_error_m, d->position_sigma_warn_m);
}

void loadPrior(KeyLoader& keys, PriorConfig* c) {
  keys.number("initial_pose/x", &c->x);
  keys.number("initial_pose/y", &c->y);
  keys.number("initial_pose/z", &c->z);
  keys.degrees("initial_pose/yaw_deg", &c->yaw_rad);
  keys.number("initial_sigma/xy", &c->sigma_xy);
  keys.number("initial_sigma/z", &c->sigma_z);
  keys.degrees("initial_sigma/yaw_deg", &c->sigma_yaw_rad);
}

}  // namespace

bool loadEstimatorConfig(const ParameterReader& reader, EstimatorConfig* config, std::string* error) {
  EstimatorConfig loaded;
  KeyLoader keys(reader, error);
  keys.degrees("runway/azimuth_deg", &loaded.runway.azimuth_rad);
  keys.points2("runway/beacons", &loaded.runway.beacons);
  keys.degrees("magnetic_declination_deg", &loaded.magnetic_declination_rad);
  loadPrior(keys, &loaded.prior);
  loadDetector(keys, &loaded.detector);
  loadFilter(keys, &loaded.filter);
  loadIntegrity(keys, &loaded.integrity);
  loadAlias(keys, &loaded.alias);
  int seed = static_cast<int>(loaded.random_seed);
  keys.integer("random_seed", &seed);
  keys.atLeast("random_seed", seed, 0);
  if (!keys.ok()) return false;
  loaded.random_seed = static_cast<unsigned>(seed);

  std::string invalid;
  if (!loaded.validate(&invalid)) {
    *error = "invalid parameter: " + invalid;
    return false;
  }
  *config = loaded;
  return true;
}

bool loadPipelineOptions(const ParameterReader& reader, PipelineOptions* options, std::string* error) {
  PipelineOptions loaded;
  KeyLoader keys(reader, error);
  keys.text("runway_frame", &loaded.runway_frame);
  keys.text("base_frame", &loaded.base_frame);
  if (keys.ok() && loaded.runway_frame.empty()) keys.fail("runway_frame", "must not be empty");
  if (keys.ok() && loaded.base_frame.empty()) keys.fail("base_frame", "must not be empty");
  if (keys.ok() && loaded.base_frame == loaded.runway_frame) {
    keys.fail("base_frame", "must differ from runway_frame ('" + loaded.runway_frame + "')");
  }

  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy_deg = Eigen::Vector3d::Zero();
  const bool has_xyz = keys.vector3("camera_fallback/xyz", &xyz);
  const bool has_rpy = keys.vector3("camera_fallback/rpy_deg", &rpy_deg);
  if (has_xyz != has_rpy) {
    keys.fail(has_xyz ? "camera_fallback/rpy_deg" : "camera_fallback/xyz",
              "camera_fallback/xyz and camera_fallback/rpy_deg must be given together");
  }
  loaded.has_camera_fallback = has_xyz && has_rpy;
  // Same convention as static_transform_publisher: fixed-axis roll, pitch, yaw.
  loaded.camera_fallback.linear() =
      rotationFromYawPitchRoll(degToRad(rpy_deg.z()), degToRad(rpy_deg.y()), degToRad(rpy_deg.x()));
  loaded.camera_fallback.translation() = xyz;

  keys.number("camera_tf_wait_s", &loaded.camera_tf_wait_s);
  keys.atLeast("camera_tf_wait_s", loaded.camera_tf_wait_s, 0.0);
  keys.number("max_future_s", &loaded.max_future_s);
  keys.positive("max_future_s", loaded.max_future_s);
  keys.number("time_jump_s", &loaded.time_jump_s);
  keys.positive("time_jump_s", loaded.time_jump_s);
  if (!keys.ok()) return false;
  *options = loaded;
  return true;
}

bool loadOutputOptions(const ParameterReader& reader, const PipelineOptions& pipeline, OutputOptions* options,
                       std::string* error) {
  OutputOptions loaded;
  KeyLoader keys(reader, error);
  keys.text("odom_frame", &loaded.odom_frame);
  if (keys.ok() && !loaded.odom_frame.empty() &&
      (loaded.odom_frame == pipeline.runway_frame || loaded.odom_frame == pipeline.base_frame)) {
    keys.fail("odom_frame", "must differ from runway_frame and base_frame");
  }
  keys.flag("publish_tf", &loaded.publish_tf);
  keys.number("transform_tolerance_s", &loaded.transform_tolerance_s);
  keys.atLeast("transform_tolerance_s", loaded.transform_tolerance_s, 0.0);
  keys.number("particles_rate_hz", &loaded.particles_rate_hz);
  keys.atLeast("particles_rate_hz", loaded.particles_rate_hz, 0.0);
  keys.number("camera_info_warn_s", &loaded.camera_info_warn_s);
  keys.positive("camera_info_warn_s", loaded.camera_info_warn_s);
  keys.number("guidance/glide_slope_deg", &loaded.guidance.glide_slope_deg);
  keys.number("guidance/aim_point_x_m", &loaded.guidance.aim_point_x_m);
  keys.number("guidance/localizer_x_m", &loaded.guidance.localizer_x_m);
  keys.number("guidance/min_angular_range_m", &loaded.guidance.min_angular_range_m);
  loadDiagnostics(keys, &loaded.diagnostics);
  std::string invalid;
  if (keys.ok() && !loaded.guidance.validate(&invalid)) {
    *error = "invalid parameter: " + invalid;
    return false;
  }
  if (!keys.ok()) return false;
  *options = loaded;
  return true;
}

bool loadExposureConfig(const ParameterReader& reader, ExposureConfig* config, std::string* error) {
  ExposureConfig loaded;
  KeyLoader keys(reader, error);
  keys.flag("exposure/enabled", &loaded.enabled);
  keys.number("exposure/initial", &loaded.initial);
  keys.number("exposure/min", &loaded.min);
  keys.number("exposure/max", &loaded.max);
  keys.number("exposure/reference_distance_m", &loaded.reference_distance_m);
  keys.number("exposure/band_min_at_reference", &loaded.band_min_at_reference);
  keys.number("exposure/band_max_at_reference", &loaded.band_max_at_reference);
  keys.number("exposure/min_distance_m", &loaded.min_distance_m);
  keys.number("exposure/far_max_blob_area_px", &loaded.far_max_blob_area_px);
  keys.number("exposure/near_max_blob_area_px", &loaded.near_max_blob_area_px);
  keys.number("exposure/far_distance_m", &loaded.far_distance_m);
  keys.number("exposure/near_distance_m", &loaded.near_distance_m);
  keys.number("exposure/target_blob_fraction", &loaded.target_blob_fraction);
  keys.number("exposure/blob_area_per_log_exposure_px", &loaded.blob_area_per_log_exposure_px);
  keys.number("exposure/blob_deadband_px", &loaded.blob_deadband_px);
  keys.number("exposure/unsaturated_target_peak", &loaded.unsaturated_target_peak);
  keys.number("exposure/gain", &loaded.gain);
  keys.number("exposure/max_step_up", &loaded.max_step_up);
  keys.number("exposure/max_step_down", &loaded.max_step_down);
  keys.integer("exposure/search_after_frames", &loaded.search_after_frames);
  keys.number("exposure/search_step", &loaded.search_step);
  if (!keys.ok()) return false;
  std::string invalid;
  if (!loaded.validate(&invalid)) {
    *error = "invalid parameter: " + invalid;
    return false;
  }
  *config = loaded;
  return true;
}

}  // namespace beacon_landing
