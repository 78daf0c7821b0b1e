#pragma once
/*! \file sensor_likelihoods.hpp
 *  The two auxiliary measurements: the altimeter's range along its own axis to the runway plane,
 *  and the magnetometer's tilt-compensated heading. Both are robust mixtures (a Gaussian plus a
 *  uniform outlier floor), so one bad reading can shift weights but never zero them all.
 */

#include <Eigen/Geometry>

#include "beacon_landing/core/estimator_config.hpp"
#include "beacon_landing/core/particle_set.hpp"
#include "beacon_landing/core/sensor_samples.hpp"

namespace beacon_landing {

/*! The range the altimeter of \p range (its mounting) reads to the runway plane from the base
 *  pose \p runway_from_base, along its axis; 1e9 when the axis does not point down. */
double predictedPlaneRange(const Eigen::Isometry3d& runway_from_base, const RangeSample& range);

/*! A range reading this far or farther from the prediction (5 sigma plus a metre) is a gross
 *  outlier: the refinement leaves it out, and the altimeter watch counts it. */
inline double altimeterOutlierGateM(double sigma_m) { return 5.0 * sigma_m + 1.0; }

class AltimeterLikelihood {
 public:
  explicit AltimeterLikelihood(const FilterConfig& config) : config_(config) {}

  /*! Adds the range log-likelihood; \p dt_to_frame = frame stamp - range stamp moves each particle
   *  back to the reading's time along its own climb rate. Returns false when the sensor does not
   *  look down at the plane from this attitude (nothing is added). */
  bool accumulate(const RangeSample& range, double roll, double pitch, double dt_to_frame,
                  ParticleSet* particles) const;

 private:
  FilterConfig config_;
};

class HeadingLikelihood {
 public:
  HeadingLikelihood(const FilterConfig& config, double runway_azimuth_rad, double declination_rad)
      : config_(config), runway_azimuth_rad_(runway_azimuth_rad), declination_rad_(declination_rad) {}

  /*! Runway-frame yaw of the base frame implied by a field measurement, or false when the field
   *  is almost vertical (no horizontal component to take a bearing from). */
  bool headingFromField(const Eigen::Vector3d& field_base, double roll, double pitch,
                        double* yaw_runway) const;

  void accumulate(double measured_yaw_runway, ParticleSet* particles) const;

 private:
  FilterConfig config_;
  double runway_azimuth_rad_;
  double declination_rad_;
};

}  // namespace beacon_landing
