#pragma once
/*! \file position_smoother.hpp
 *  A constant-velocity Kalman filter on the published position. Each frame's refined pose is a
 *  single-frame fix: far out it pins the along-runway position only to metres, and its errors are
 *  nearly independent from frame to frame. The filter averages that noise; close in the fixes
 *  are centimetre-sharp and dominate, so it adds no lag there.
 *
 *  Why its own velocity: the particle cloud's mean velocity is known only through the positions
 *  the cloud has been resampled to, and its error is a bias that lasts seconds (4-7 m/s at 900 m
 *  on the default approach). A smoother moved by it integrated that bias into metres of drift
 *  that the fixes, each metres uncertain, pulled back only slowly. The cloud's velocity now only
 *  starts the filter; from there the fixes alone tell the velocity, to decimetres per second
 *  within seconds.
 *
 *  Given the accelerometer's acceleration over the frame interval, the prediction integrates it
 *  (the fixes then only correct its error), so braking on the rollout and the flare do not make
 *  it lag: close in the fixes pin the along-runway position only to decimetres a frame, and a
 *  constant-velocity model under 2 m/s^2 of braking stood 0.1-0.17 m behind for a second.
 */

#include <Eigen/Core>

namespace beacon_landing {

struct PositionSmootherOptions {
  /*! Spectral density of the white acceleration the velocity may take up (gusts, the flare,
   *  braking), (m/s^2)^2 per Hz. */
  double acceleration_noise_m2ps3 = 3.0;
  /*! The same when the acceleration is measured: only the accelerometer's error (its bias, the
   *  attitude's error tilting gravity into it) is left to take up. */
  double measured_acceleration_noise_m2ps3 = 0.1;
  /*! Random walk of the position on top, m^2 per second. */
  double diffusion_m2ps = 0.05;
  /*! A fix this many sigmas (Mahalanobis) away from the prediction is an outlier ... */
  double gate_sigma = 5.0;
  /*! ... and this many outliers in a row restart the filter on the fix (a new lock). */
  int restart_after_outliers = 12;
  /*! Frames further apart than this restart the filter. */
  double max_gap_s = 0.5;
  /*! coast() gives up this long after the last fix: dead reckoning bridges a moment without
   *  beacons, not a loss (the estimator passes filter/lost_timeout_s). */
  double max_coast_s = 1.0;
};

class PositionSmoother {
 public:
  explicit PositionSmoother(const PositionSmootherOptions& options = PositionSmootherOptions()) : options_(options) {}

  void reset() { active_ = false; }

  /*! Predicts to \p stamp, with the runway-frame \p acceleration over the interval when it is
   *  measured (null: constant velocity), and fuses the \p fix with covariance \p fix_covariance.
   *  \p velocity (runway frame, covariance \p velocity_covariance) starts the velocity when the
   *  filter (re)starts; otherwise the filter keeps its own. */
  void update(double stamp, const Eigen::Vector3d& velocity, const Eigen::Matrix3d& velocity_covariance,
              const Eigen::Vector3d& fix, const Eigen::Matrix3d& fix_covariance,
              const Eigen::Vector3d* acceleration = nullptr);

  /*! Predicts to \p stamp without a fix, for a frame that has none (too few beacons matched
   *  for a refinement): the position coasts on the filter's velocity and the measured
   *  \p acceleration (null: constant velocity), its covariance grown. Returns false, the filter
   *  inactive, when it was inactive, \p stamp lies beyond max_gap_s of its last frame or beyond
   *  max_coast_s of its last fix. */
  bool coast(double stamp, const Eigen::Vector3d* acceleration = nullptr);

  bool active() const { return active_; }
  double stamp() const { return stamp_; }

  Eigen::Vector3d position() const { return state_.head<3>(); }
  Eigen::Vector3d velocity() const { return state_.tail<3>(); }
  Eigen::Matrix3d covariance() const { return covariance_.topLeftCorner<3, 3>(); }

 private:
  using Vector6d = Eigen::Matrix<double, 6, 1>;
  using Matrix6d = Eigen::Matrix<double, 6, 6>;

  /*! The prediction step to \p stamp; false when the filter must restart instead (inactive, not
   *  later, or beyond max_gap_s). */
  bool predict(double stamp, const Eigen::Vector3d* acceleration);
  void restart(double stamp, const Eigen::Vector3d& velocity, const Eigen::Matrix3d& velocity_covariance,
               const Eigen::Vector3d& fix, const Eigen::Matrix3d& fix_covariance);

  PositionSmootherOptions options_;
  bool active_ = false;
  double stamp_ = 0.0;
  double last_fix_stamp_ = 0.0;  // of the last update() with a fix
  int outliers_in_a_row_ = 0;
  Vector6d state_ = Vector6d::Zero();  // position, velocity (runway frame)
  Matrix6d covariance_ = Matrix6d::Identity();
};

}  // namespace beacon_landing
