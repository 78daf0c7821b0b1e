#pragma once
/*! \file motion_model.hpp
 *  The paper's prediction step: the IMU's yaw change (plus noise) turns each particle, and its
 *  position moves along its own movement direction at its own speed (eq. 2). Movement azimuth,
 *  movement pitch and speed are random walks; the movement azimuth also follows the heading
 *  change, so a crab angle (heading minus track) persists through turns. The IMU's roll and
 *  pitch errors are slow mean-reverting (Ornstein-Uhlenbeck) processes.
 */

#include <Eigen/Core>

#include "beacon_landing/core/estimator_config.hpp"
#include "beacon_landing/core/particle_set.hpp"

namespace beacon_landing {

class MotionModel {
 public:
  explicit MotionModel(const FilterConfig& config) : config_(config) {}

  /*! Moves every particle over \p dt seconds; \p yaw_change is the IMU's, in radians.
   *  \p noise_scale widens the random walks (coasting while lost). */
  void predict(double dt, double yaw_change, double noise_scale, ParticleSet* particles,
               FastRandom* rng) const;

  /*! Roughening after resampling (Gordon et al.): jitter proportional to the cloud's spread, so
   *  duplicated particles separate and the cloud cannot collapse onto one point. */
  void roughen(const CloudMoments& moments, ParticleSet* particles, FastRandom* rng) const;

  /*! Moves a small random fraction of the particles by a uniform jump along the runway axis.
   *  Beacon rows with regular spacing look almost the same from one spacing further on; without
   *  these probes a cloud locked on such an alias would never see the true mode's better fit
   *  (the "random particle injection" of augmented MCL, restricted to the ambiguous axis). */
  void injectAlongRunway(ParticleSet* particles, FastRandom* rng) const;

  /*! Moves a small random fraction of the particles onto draws from the refined pose's Gaussian
   *  (\p pose: x y z yaw pitch roll, \p covariance of the same order); \p roll and \p pitch
   *  are the IMU's, the draws' attitude becomes the particles' offsets to them. Far out the
   *  likelihood's valley (along the runway, height, pitch and roll trading against each other)
   *  is long and flat: the cloud can drift along it, metres from the refinement's optimum, and
   *  an altimeter reading that cuts the valley then picks the particles at the wrong place in
   *  it. The probes keep the cloud's support where the refinement is. Each keeps the motion
   *  (track, climb, speed) and the weight of the particle it replaces. */
  void injectAroundPose(const Eigen::Matrix<double, 6, 1>& pose, const Eigen::Matrix<double, 6, 6>& covariance,
                        double roll, double pitch, ParticleSet* particles, FastRandom* rng) const;

 private:
  FilterConfig config_;
};

}  // namespace beacon_landing
