#pragma once
/*! \file integrity_monitor.hpp
 *  A per-frame consistency check of the measurements against the estimate, in the spirit of
 *  RAIM: project the beacons from the estimated pose, associate each visible one with its nearest
 *  light, and test the normalised reprojection residuals of the matched lights with a
 *  chi-square test (2 per light minus the 6 pose parameters degrees of freedom; a light that
 *  several beacons claim, their merged image far out, is compared with their mean
 *  projection). Together with the fraction of visible beacons matched this gives integrity_ok.
 *  The protection levels bound the horizontal and vertical position error at the configured
 *  confidence under the fault-free hypothesis: the pose covariance, inflated by the observed
 *  residual scale when the residuals are larger than expected. ROS-free.
 */

#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "beacon_landing/core/camera_model.hpp"
#include "beacon_landing/core/estimator_config.hpp"

namespace beacon_landing {

/*! Why integrity is (not) given, first failing check wins. */
enum class IntegrityVerdict {
  kOk = 0,
  kNotTracking = 1,         // the filter has no lock: nothing to vouch for
  kTooFewMatched = 2,       // fewer than integrity/min_matched beacons matched
  kLowMatchedFraction = 3,  // too many visible beacons without a light: wrong pose or occlusion
  kResidualsTooLarge = 4,   // the chi-square test on the residuals failed
  kSettling = 5,            // tracking for less than integrity/min_tracking_s: an along-track alias
                            // (the rows shifted by one spacing) is consistent frame by frame
  kAliasNotRuledOut = 6,    // a layout alias keeps more than 1 - integrity/confidence of the
                            // posterior (alias_monitor.hpp): the lights fit it as well
};
const char* toString(IntegrityVerdict verdict);

struct IntegrityResult {
  bool integrity_ok = false;
  IntegrityVerdict verdict = IntegrityVerdict::kNotTracking;
  int visible_beacons = 0;
  int matched_beacons = 0;
  double matched_fraction = 0.0;
  /*! Sum of squared residuals over residual_sigma_px^2, its degrees of freedom and threshold. */
  double chi_square = 0.0;
  int degrees_of_freedom = 0;
  double chi_square_threshold = 0.0;
  double rms_residual_px = 0.0;  // per matched light (2-D distance)
  double horizontal_protection_level_m = 0.0;
  double vertical_protection_level_m = 0.0;
};

class IntegrityMonitor {
 public:
  /*! \p config must have passed EstimatorConfig::validate(). The quantiles are computed here. */
  explicit IntegrityMonitor(const IntegrityConfig& config);

  /*! \p tracking_for_s: time since the filter entered TRACKING; \p runway_to_base: the estimate; \p position_covariance: its 3x3 position block (runway
   *  frame); \p ideal_lights: the frame's detections in ideal pixels; a beacon is matched when
   *  a light lies within \p match_radius_px of its projection. No allocation up to the reserved
   *  light count (not thread-safe: one monitor per estimator). */
  IntegrityResult evaluate(bool tracking, double tracking_for_s, const Eigen::Isometry3d& runway_to_base,
                           const Eigen::Matrix3d& position_covariance, const CameraModel& camera,
                           const Eigen::Isometry3d& base_to_camera, const std::vector<Eigen::Vector2d>& beacons,
                           const std::vector<Eigen::Vector2d>& ideal_lights, double match_radius_px) const;

  /*! Sizes the per-light scratch for up to \p max_lights lights: evaluate() then never allocates. */
  void reserveLights(size_t max_lights) const {
    claimants_.reserve(max_lights);
    claimed_sum_.reserve(max_lights);
  }

  /*! The chi-square threshold for \p dof degrees of freedom at the false-alarm probability:
   *  exact for even dof up to 122, Wilson-Hilferty's approximation otherwise. */
  double chiSquareThreshold(int dof) const;
  /*! Multipliers of the sigma for the protection levels (2-D and 1-D at the confidence). */
  double horizontalFactor() const { return horizontal_factor_; }
  double verticalFactor() const { return vertical_factor_; }

 private:
  IntegrityConfig config_;
  double horizontal_factor_ = 0.0;
  double vertical_factor_ = 0.0;
  double false_alarm_quantile_ = 0.0;  // standard normal quantile of 1 - false_alarm_probability
  /*! Exact thresholds for even degrees of freedom 2 * index (up to 64 matched beacons). */
  std::array<double, 62> even_thresholds_{};
  /*! Per light: how many beacons it is nearest to, and the sum of their projections. */
  mutable std::vector<int> claimants_;
  mutable std::vector<Eigen::Vector2d> claimed_sum_;
};

/*! The standard normal quantile: P(N(0,1) <= z) = p, for p in (0, 1). */
double standardNormalQuantile(double p);

}  // namespace beacon_landing
