#include "beacon_landing/core/exposure_controller.hpp"

#include <algorithm>
#include <cmath>

namespace beacon_landing {

namespace {

// Peaks below this (a dark frame's "lights") are taken as this: the step stays finite.
constexpr double kMinPeak = 1e-3;

bool positiveFinite(double value) { return std::isfinite(value) && value > 0.0; }

}  // namespace

const char* toString(ExposureMode mode) {
  switch (mode) {
    case ExposureMode::kHold:
      return "hold";
    case ExposureMode::kBlobLimit:
      return "blob limit";
    case ExposureMode::kRaiseToSaturation:
      return "raise to saturation";
    case ExposureMode::kSearch:
      return "search";
  }
  return "unknown";
}

bool ExposureConfig::validate(std::string* error) const {
  auto fail = [error](const std::string& text) {
    *error = text;
    return false;
  };
  const struct {
    const char* key;
    double value;
  } positives[] = {{"exposure/initial", initial},
                   {"exposure/min", min},
                   {"exposure/max", max},
                   {"exposure/reference_distance_m", reference_distance_m},
                   {"exposure/band_min_at_reference", band_min_at_reference},
                   {"exposure/band_max_at_reference", band_max_at_reference},
                   {"exposure/min_distance_m", min_distance_m},
                   {"exposure/far_max_blob_area_px", far_max_blob_area_px},
                   {"exposure/near_max_blob_area_px", near_max_blob_area_px},
                   {"exposure/far_distance_m", far_distance_m},
                   {"exposure/near_distance_m", near_distance_m},
                   {"exposure/blob_area_per_log_exposure_px", blob_area_per_log_exposure_px},
                   {"exposure/gain", gain},
                   {"exposure/max_step_up", max_step_up},
                   {"exposure/max_step_down", max_step_down},
                   {"exposure/search_step", search_step}};
  for (const auto& p : positives) {
    if (!positiveFinite(p.value)) return fail(std::string(p.key) + " must be positive and finite");
  }
  if (!(max > min)) return fail("exposure/max must exceed exposure/min");
  if (initial < min || initial > max) return fail("exposure/initial must lie in [exposure/min, exposure/max]");
  if (!(band_max_at_reference > band_min_at_reference)) {
    return fail("exposure/band_max_at_reference must exceed exposure/band_min_at_reference");
  }
  if (!(far_distance_m > near_distance_m)) return fail("exposure/far_distance_m must exceed exposure/near_distance_m");
  if (!(target_blob_fraction > 0.0 && target_blob_fraction <= 1.0)) {
    return fail("exposure/target_blob_fraction must be in (0, 1]");
  }
  if (!(unsaturated_target_peak > 1.0 && std::isfinite(unsaturated_target_peak))) {
    return fail("exposure/unsaturated_target_peak must exceed 1 (full scale) and be finite");
  }
  if (!(blob_deadband_px >= 0.0 && std::isfinite(blob_deadband_px))) {
    return fail("exposure/blob_deadband_px must be finite and not negative");
  }
  if (!(gain <= 1.0)) return fail("exposure/gain must be at most 1 (larger steps overshoot)");
  if (search_after_frames < 1) return fail("exposure/search_after_frames must be at least 1");
  return true;
}

ExposureController::ExposureController(const ExposureConfig& config) : config_(config), command_(config.initial) {}

void ExposureController::reset() {
  command_ = config_.initial;
  mode_ = ExposureMode::kHold;
  frames_without_lights_ = 0;
  search_direction_ = 1;
}

ExposureLimits ExposureController::limits(const FrameResult* estimate) const {
  ExposureLimits limits{config_.min, config_.max, config_.far_max_blob_area_px};
  if (!estimate || estimate->state != EstimatorState::kTracking || !std::isfinite(estimate->distance_to_landing_point_m)) {
    return limits;
  }
  const double d = std::max(config_.min_distance_m, estimate->distance_to_landing_point_m);
  const double scale = (d / config_.reference_distance_m) * (d / config_.reference_distance_m);
  // The band is intersected with the camera's range; where they miss, the nearer edge wins.
  limits.min = std::clamp(config_.band_min_at_reference * scale, config_.min, config_.max);
  limits.max = std::clamp(config_.band_max_at_reference * scale, limits.min, config_.max);
  const double span = std::log(config_.far_distance_m / config_.near_distance_m);
  const double far_share = std::clamp(std::log(d / config_.near_distance_m) / span, 0.0, 1.0);
  limits.max_blob_area_px =
      config_.near_max_blob_area_px + far_share * (config_.far_max_blob_area_px - config_.near_max_blob_area_px);
  return limits;
}

double ExposureController::searchStep(const ExposureLimits& limits) {
  const double log_command = std::log(command_);
  if (log_command >= std::log(limits.max)) search_direction_ = -1;
  if (log_command <= std::log(limits.min)) search_direction_ = 1;
  return search_direction_ * config_.search_step;
}

double ExposureController::update(const ExposureObservation& observation, const FrameResult* estimate) {
  const ExposureLimits limits = this->limits(estimate);
  double step = 0.0;
  if (!observation.valid) {
    mode_ = ExposureMode::kHold;
  } else if (observation.lights == 0) {
    ++frames_without_lights_;
    mode_ = frames_without_lights_ >= config_.search_after_frames ? ExposureMode::kSearch : ExposureMode::kHold;
    if (mode_ == ExposureMode::kSearch) step = searchStep(limits);
  } else {
    frames_without_lights_ = 0;
    if (observation.saturated_lights > 0) {
      mode_ = ExposureMode::kBlobLimit;
      const double target = config_.target_blob_fraction * limits.max_blob_area_px;
      const double error_px = target - observation.largest_saturated_blob_px;
      if (std::abs(error_px) > config_.blob_deadband_px) {
        step = config_.gain * error_px / config_.blob_area_per_log_exposure_px;
      }
    } else {
      mode_ = ExposureMode::kRaiseToSaturation;
      const double peak = std::max(kMinPeak, observation.brightest_peak);
      step = config_.gain * std::log(config_.unsaturated_target_peak / peak);
    }
    step = std::clamp(step, -config_.max_step_down, config_.max_step_up);
  }
  command_ = std::clamp(command_ * std::exp(step), limits.min, limits.max);
  return command_;
}

}  // namespace beacon_landing
