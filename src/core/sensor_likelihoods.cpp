#include "beacon_landing/core/sensor_likelihoods.hpp"

#include <algorithm>
#include <cmath>

#include "beacon_landing/core/fast_sincos.hpp"
#include "beacon_landing/core/geometry.hpp"
#include "beacon_landing/core/vector_clones.hpp"

namespace beacon_landing {

namespace {
// The altimeter must look at least this much downward for a plane-range prediction.
constexpr double kMinDownwardCosine = 0.3;
// Outlier density of the heading mixture: uniform over the circle.
constexpr double kUniformHeadingDensity = 1.0 / (2.0 * kPi);
// A horizontal field component below this fraction of the total gives no usable bearing.
constexpr double kMinHorizontalFraction = 0.05;

/*! What AltimeterLikelihood::accumulate works out once per frame for its per-particle loop. */
struct AltimeterStep {
  double range, sigma, dt_to_frame, sensor_height_offset, inv_cos, log_inlier, log_outlier;
};

/*! The altimeter's max-mixture log-likelihood added to every particle's, in a branch-free loop
 *  the compiler vectorises (vector_clones.hpp; fastSinCos is lane-wise). */
BEACON_LANDING_VECTOR_CLONES
void addAltimeterLogLikelihood(const AltimeterStep& step, int n, const double* __restrict z,
                               const double* __restrict speed, const double* __restrict climb,
                               double* __restrict log_weight) {
  for (int i = 0; i < n; ++i) {
    const double z_then = z[i] - speed[i] * fastSinCos(climb[i]).sin * step.dt_to_frame;
    const double predicted = (z_then + step.sensor_height_offset) * step.inv_cos;
    const double r = (step.range - predicted) / step.sigma;
    log_weight[i] += std::max(step.log_inlier - 0.5 * r * r, step.log_outlier);
  }
}
}  // namespace

double predictedPlaneRange(const Eigen::Isometry3d& runway_from_base, const RangeSample& range) {
  const Eigen::Isometry3d sensor = runway_from_base * range.base_to_sensor;
  const Eigen::Vector3d axis = sensor.linear() * Eigen::Vector3d::UnitX();
  return axis.z() < -1e-3 ? sensor.translation().z() / -axis.z() : 1e9;
}

bool AltimeterLikelihood::accumulate(const RangeSample& range, double roll, double pitch,
                                     double dt_to_frame, ParticleSet* p) const {
  const Eigen::Matrix3d r_pr = rotationFromYawPitchRoll(0.0, pitch, roll);
  // Yaw does not change the sensor's height or the vertical part of its axis.
  const Eigen::Vector3d axis = r_pr * range.base_to_sensor.linear() * Eigen::Vector3d::UnitX();
  if (-axis.z() < kMinDownwardCosine) return false;
  const double sensor_height_offset = (r_pr * range.base_to_sensor.translation()).z();
  const double sigma = config_.altimeter_sigma_m;
  const double inlier_norm = 1.0 / (std::sqrt(2.0 * kPi) * sigma);
  // Outliers spread uniformly over a generous span of ranges.
  const double outlier_density = config_.altimeter_outlier_ratio / std::max(10.0, 4.0 * range.range);
  // Max-mixture: the larger of the inlier and the outlier log-density, which differs from the
  // true mixture by at most log 2 and costs no exp or log per particle.
  const double log_inlier = std::log((1.0 - config_.altimeter_outlier_ratio) * inlier_norm);
  const double log_outlier = std::log(std::max(outlier_density, 1e-300));
  const AltimeterStep step{range.range, sigma, dt_to_frame, sensor_height_offset, 1.0 / -axis.z(), log_inlier,
                           log_outlier};
  addAltimeterLogLikelihood(step, p->size(), p->z.data(), p->speed.data(), p->climb.data(), p->log_weight.data());
  return true;
}

bool HeadingLikelihood::headingFromField(const Eigen::Vector3d& field_base, double roll, double pitch,
                                         double* yaw_runway) const {
  // Rotate the field into the yaw-only (level) frame of the body; its horizontal direction is
  // magnetic north seen from the nose.
  const Eigen::Vector3d level = rotationFromYawPitchRoll(0.0, pitch, roll) * field_base;
  const double horizontal = level.head<2>().norm();
  if (!(horizontal > kMinHorizontalFraction * level.norm())) return false;
  const double north_bearing_in_body = std::atan2(level.y(), level.x());  // CCW from the nose
  // Magnetic north lies at ENU yaw pi/2 - declination, the runway axis at pi/2 - azimuth.
  const double yaw_enu = (kPi / 2.0 - declination_rad_) - north_bearing_in_body;
  *yaw_runway = wrapAngle(yaw_enu - runwayAxisEnuYaw(runway_azimuth_rad_));
  return true;
}

void HeadingLikelihood::accumulate(double measured_yaw_runway, ParticleSet* p) const {
  const double sigma = degToRad(config_.heading_sigma_deg);
  const double inlier_norm = 1.0 / (std::sqrt(2.0 * kPi) * sigma);
  // A hard-iron offset or a nearby motor makes heading outliers common: keep a fat floor.
  constexpr double kOutlierRatio = 0.1;
  const double log_inlier = std::log((1.0 - kOutlierRatio) * inlier_norm);
  const double log_outlier = std::log(kOutlierRatio * kUniformHeadingDensity);
  const int n = p->size();
  for (int i = 0; i < n; ++i) {
    const double r = wrapAngle(p->yaw[i] - measured_yaw_runway) / sigma;
    p->log_weight[i] += std::max(log_inlier - 0.5 * r * r, log_outlier);  // max-mixture, as above
  }
}

}  // namespace beacon_landing
