#pragma once
/*! \file exposure_controller.hpp
 *  The paper's exposure law: at long range as many saturated pixels as possible, but no
 *  saturated connected component larger than a small area; limits that follow the estimated
 *  distance, because the beacons' power and the camera's sensitivity are known.
 *
 *  The controller works on the logarithm of the relative exposure. Per frame:
 *  - a light saturated beyond the blob limit, or the largest saturated blob off its target
 *    (target_blob_fraction of the limit): step by gain * (target - area) / blob_area_per_log_exposure_px
 *    (a Gaussian spot's saturated area grows by 2 pi sigma^2 per e-fold of exposure), none within
 *    blob_deadband_px of the target: areas come in whole pixels, the command should not dither;
 *  - lights but none saturated: step by gain * ln(unsaturated_target_peak / brightest peak), up
 *    towards saturating the brightest light;
 *  - no lights for search_after_frames frames: sweep the allowed range up and down (search);
 *  - no usable frame: hold.
 *  Steps are clamped to max_step_up / max_step_down per frame, and the command to the limits.
 *  While TRACKING the limits are [band_min, band_max]_at_reference * (d / reference)^2 (d floored
 *  at min_distance_m) inside the absolute [min, max]: a beacon's signal falls as 1/d^2. The blob
 *  limit goes from far_max_blob_area_px (d >= far_distance_m) to near_max_blob_area_px
 *  (d <= near_distance_m), log-linear in d: close up the emitters are resolved discs, so a
 *  saturated core is larger, but a bloom that merges neighbours must still be stopped. Without
 *  an estimate (initialising, lost) only the absolute limits and the far blob limit apply.
 */

#include <string>

#include "beacon_landing/core/landing_estimator.hpp"
#include "beacon_landing/core/saturation_analyzer.hpp"

namespace beacon_landing {

struct ExposureConfig {
  bool enabled = true;                        // exposure/enabled: publish ~exposure_command
  double initial = 1.0;                       // exposure/initial: command before the first frame
  double min = 0.001;                         // exposure/min: the camera's range
  double max = 5.0;                           // exposure/max
  double reference_distance_m = 1000.0;       // exposure/reference_distance_m: of the band below
  double band_min_at_reference = 0.2;         // exposure/band_min_at_reference: lower limit while tracking, at the reference distance
  double band_max_at_reference = 20.0;        // exposure/band_max_at_reference: upper limit while tracking, at the reference distance
  double min_distance_m = 100.0;              // exposure/min_distance_m: floor of d in the band scaling
  double far_max_blob_area_px = 6.0;          // exposure/far_max_blob_area_px: blob limit at long range
  double near_max_blob_area_px = 30.0;        // exposure/near_max_blob_area_px: blob limit close up
  double far_distance_m = 800.0;              // exposure/far_distance_m: far blob limit from here on
  double near_distance_m = 100.0;             // exposure/near_distance_m: near blob limit from here in
  double target_blob_fraction = 0.6;          // exposure/target_blob_fraction: of the limit, aimed at
  double blob_area_per_log_exposure_px = 3.0; // exposure/blob_area_per_log_exposure_px
  double blob_deadband_px = 1.0;              // exposure/blob_deadband_px: no step this close to the target
  double unsaturated_target_peak = 1.5;       // exposure/unsaturated_target_peak: full scales aimed at
  double gain = 0.5;                          // exposure/gain: of the log-exposure step
  double max_step_up = 0.15;                  // exposure/max_step_up: ln(exposure) per frame
  double max_step_down = 0.5;                 // exposure/max_step_down: ln(exposure) per frame
  int search_after_frames = 10;               // exposure/search_after_frames: without lights
  double search_step = 0.1;                   // exposure/search_step: ln(exposure) per frame

  /*! False with the first bad parameter named ("exposure/max must exceed exposure/min"). */
  bool validate(std::string* error) const;
};

/*! What the controller did on the last frame (diagnostics, tests). */
enum class ExposureMode { kHold, kBlobLimit, kRaiseToSaturation, kSearch };
const char* toString(ExposureMode mode);

/*! Exposure range and blob limit for one frame. */
struct ExposureLimits {
  double min = 0.0;
  double max = 0.0;
  double max_blob_area_px = 0.0;
};

class ExposureController {
 public:
  /*! \p config must have passed validate(). */
  explicit ExposureController(const ExposureConfig& config);

  /*! One frame: its observation and the estimate it produced (null: no estimate). Returns the
   *  relative exposure to use from the next frame on. */
  double update(const ExposureObservation& observation, const FrameResult* estimate);

  /*! The limits that apply with this estimate (null: none). */
  ExposureLimits limits(const FrameResult* estimate) const;

  double command() const { return command_; }
  ExposureMode mode() const { return mode_; }
  const ExposureConfig& config() const { return config_; }
  /*! Back to the initial exposure (time jumps, re-initialisation). */
  void reset();

 private:
  double searchStep(const ExposureLimits& limits);

  ExposureConfig config_;
  double command_;
  ExposureMode mode_ = ExposureMode::kHold;
  int frames_without_lights_ = 0;
  int search_direction_ = 1;
};

}  // namespace beacon_landing
