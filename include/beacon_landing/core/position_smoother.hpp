#pragma once
/*! \file position_smoother.hpp
 *  A Kalman filter on the published position. Each frame's refined pose is a single-frame fix:
 *  far out it pins the along-runway position only to metres, and its errors are nearly
 *  independent from frame to frame. Moving the previous estimate by the cloud's velocity and
 *  fusing it with the new fix averages that noise; close in the fixes are centimetre-sharp and
 *  dominate, so the smoother adds no lag there.
 */

#include <Eigen/Core>

namespace beacon_landing {

struct PositionSmootherOptions {
  /*! Random walk of the position beyond the velocity's own uncertainty, m^2 per second (gusts,
   *  the velocity's error). */
  double diffusion_m2ps = 0.5;
  /*! A fix this many sigmas (Mahalanobis) away from the prediction is an outlier ... */
  double gate_sigma = 5.0;
  /*! ... and this many outliers in a row restart the filter on the fix (a new lock). */
  int restart_after_outliers = 3;
  /*! Frames further apart than this restart the filter. */
  double max_gap_s = 0.5;
};

class PositionSmoother {
 public:
  explicit PositionSmoother(const PositionSmootherOptions& options = PositionSmootherOptions()) : options_(options) {}

  void reset() { active_ = false; }

  /*! Predicts to \p stamp with \p velocity (runway frame, its covariance \p velocity_covariance)
   *  and fuses the \p fix with covariance \p fix_covariance. */
  void update(double stamp, const Eigen::Vector3d& velocity, const Eigen::Matrix3d& velocity_covariance,
              const Eigen::Vector3d& fix, const Eigen::Matrix3d& fix_covariance);

  const Eigen::Vector3d& position() const { return position_; }
  const Eigen::Matrix3d& covariance() const { return covariance_; }

 private:
  void restart(double stamp, const Eigen::Vector3d& fix, const Eigen::Matrix3d& fix_covariance);

  PositionSmootherOptions options_;
  bool active_ = false;
  double stamp_ = 0.0;
  int outliers_in_a_row_ = 0;
  Eigen::Vector3d position_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance_ = Eigen::Matrix3d::Identity();
};

}  // namespace beacon_landing
