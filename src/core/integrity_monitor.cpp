#include "beacon_landing/core/integrity_monitor.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

namespace beacon_landing {

namespace {

constexpr int kPoseParameters = 6;

/*! P(chi-square with \p dof degrees of freedom > x) for even dof: the Poisson sum
 *  exp(-x/2) * sum_{i < dof/2} (x/2)^i / i!. */
double chiSquareSurvivalEvenDof(int dof, double x) {
  const double half = 0.5 * x;
  double term = 1.0, sum = 1.0;
  for (int i = 1; i < dof / 2; ++i) {
    term *= half / i;
    sum += term;
  }
  return std::exp(-half) * sum;
}

/*! The x with survival(x) = p, by bisection (survival falls with x). */
double chiSquareQuantileEvenDof(int dof, double p) {
  double lo = 0.0, hi = 10.0 * dof + 200.0;
  for (int i = 0; i < 200 && hi - lo > 1e-10 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (chiSquareSurvivalEvenDof(dof, mid) > p) lo = mid; else hi = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

const char* toString(IntegrityVerdict verdict) {
  switch (verdict) {
    case IntegrityVerdict::kOk: return "OK";
    case IntegrityVerdict::kNotTracking: return "NOT_TRACKING";
    case IntegrityVerdict::kTooFewMatched: return "TOO_FEW_MATCHED";
    case IntegrityVerdict::kLowMatchedFraction: return "LOW_MATCHED_FRACTION";
    case IntegrityVerdict::kResidualsTooLarge: return "RESIDUALS_TOO_LARGE";
    case IntegrityVerdict::kSettling: return "SETTLING";
    case IntegrityVerdict::kAliasNotRuledOut: return "ALIAS_NOT_RULED_OUT";
  }
  return "UNKNOWN";
}

double standardNormalQuantile(double p) {
  // Bisection on the complementary error function: exact to double precision, and only used
  // when the configuration is set, never per frame.
  double lo = -40.0, hi = 40.0;
  for (int i = 0; i < 200 && hi - lo > 1e-13; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p) lo = mid; else hi = mid;
  }
  return 0.5 * (lo + hi);
}

IntegrityMonitor::IntegrityMonitor(const IntegrityConfig& config) : config_(config) {
  // Vertical: two-sided normal bound. Horizontal: the radius that holds the 2-D error with the
  // confidence when both axes had the larger sigma (Rayleigh), an upper bound for any ellipse.
  vertical_factor_ = standardNormalQuantile(0.5 * (1.0 + config.confidence));
  horizontal_factor_ = std::sqrt(-2.0 * std::log(1.0 - config.confidence));
  false_alarm_quantile_ = standardNormalQuantile(1.0 - config.false_alarm_probability);
  // The residual test's degrees of freedom (2 per beacon minus 6) are even: exact thresholds.
  for (size_t half_dof = 1; half_dof < even_thresholds_.size(); ++half_dof) {
    even_thresholds_[half_dof] =
        chiSquareQuantileEvenDof(2 * static_cast<int>(half_dof), config.false_alarm_probability);
  }
}

double IntegrityMonitor::chiSquareThreshold(int dof) const {
  if (dof <= 0) return 0.0;
  if (dof % 2 == 0 && static_cast<size_t>(dof / 2) < even_thresholds_.size()) return even_thresholds_[dof / 2];
  // Wilson-Hilferty: (chi2/k)^(1/3) is close to normal; within 1 % of the exact quantile for k >= 5.
  const double k = dof;
  const double c = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - c + false_alarm_quantile_ * std::sqrt(c), 3);
}

IntegrityResult IntegrityMonitor::evaluate(bool tracking, double tracking_for_s, const Eigen::Isometry3d& runway_to_base,
                                           const Eigen::Matrix3d& position_covariance, const CameraModel& camera,
                                           const Eigen::Isometry3d& base_to_camera,
                                           const std::vector<Eigen::Vector2d>& beacons,
                                           const std::vector<Eigen::Vector2d>& ideal_lights,
                                           double match_radius_px) const {
  IntegrityResult r;
  const Eigen::Isometry3d camera_from_runway = (runway_to_base * base_to_camera).inverse();
  const double radius2 = match_radius_px * match_radius_px;
  // Far out a row's far beacons fall within a pixel or two of each other and the detector sees
  // one light: a light nearest to several beacons is tested against the mean of their
  // projections, 2 degrees of freedom per light, not a residual of half their separation each.
  claimants_.assign(ideal_lights.size(), 0);
  claimed_sum_.assign(ideal_lights.size(), Eigen::Vector2d::Zero());
  for (const Eigen::Vector2d& beacon : beacons) {
    const Eigen::Vector3d p = camera_from_runway * Eigen::Vector3d(beacon.x(), beacon.y(), 0.0);
    if (!(p.z() > 0.0)) continue;
    const Eigen::Vector2d ideal(camera.fx() * p.x() / p.z() + camera.cx(), camera.fy() * p.y() / p.z() + camera.cy());
    if (!camera.idealIsInImage(ideal.x(), ideal.y())) continue;
    ++r.visible_beacons;
    double nearest2 = std::numeric_limits<double>::infinity();
    size_t nearest = 0;
    for (size_t i = 0; i < ideal_lights.size(); ++i) {
      const double d2 = (ideal_lights[i] - ideal).squaredNorm();
      if (d2 < nearest2) {
        nearest2 = d2;
        nearest = i;
      }
    }
    if (nearest2 > radius2) continue;
    ++r.matched_beacons;
    ++claimants_[nearest];
    claimed_sum_[nearest] += ideal;
  }
  double squared_residuals = 0.0;
  int matched_lights = 0;
  for (size_t i = 0; i < ideal_lights.size(); ++i) {
    if (claimants_[i] == 0) continue;
    ++matched_lights;
    squared_residuals += (ideal_lights[i] - claimed_sum_[i] / claimants_[i]).squaredNorm();
  }
  r.matched_fraction = r.visible_beacons > 0 ? static_cast<double>(r.matched_beacons) / r.visible_beacons : 0.0;
  r.rms_residual_px = matched_lights > 0 ? std::sqrt(squared_residuals / matched_lights) : 0.0;
  r.chi_square = squared_residuals / (config_.residual_sigma_px * config_.residual_sigma_px);
  r.degrees_of_freedom = std::max(0, 2 * matched_lights - kPoseParameters);
  r.chi_square_threshold = chiSquareThreshold(r.degrees_of_freedom);

  // Residuals larger than expected mean the covariance is optimistic by about their scale.
  const double residual_scale =
      r.degrees_of_freedom > 0 ? std::max(1.0, std::sqrt(r.chi_square / r.degrees_of_freedom)) : 1.0;
  const double scale = config_.covariance_inflation * residual_scale;
  const Eigen::Matrix2d horizontal = position_covariance.topLeftCorner<2, 2>();
  const double major_variance = std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(
                                                  horizontal, Eigen::EigenvaluesOnly).eigenvalues()(1));
  r.horizontal_protection_level_m = horizontal_factor_ * scale * std::sqrt(major_variance);
  r.vertical_protection_level_m = vertical_factor_ * scale * std::sqrt(std::max(0.0, position_covariance(2, 2)));

  if (!tracking) {
    r.verdict = IntegrityVerdict::kNotTracking;
  } else if (r.matched_beacons < config_.min_matched) {
    r.verdict = IntegrityVerdict::kTooFewMatched;
  } else if (r.matched_fraction < config_.min_matched_fraction) {
    r.verdict = IntegrityVerdict::kLowMatchedFraction;
  } else if (r.chi_square > r.chi_square_threshold) {
    r.verdict = IntegrityVerdict::kResidualsTooLarge;
  } else if (tracking_for_s < config_.min_tracking_s) {
    r.verdict = IntegrityVerdict::kSettling;
  } else {
    r.verdict = IntegrityVerdict::kOk;
  }
  r.integrity_ok = r.verdict == IntegrityVerdict::kOk;
  return r;
}

}  // namespace beacon_landing
