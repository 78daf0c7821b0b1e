#include "beacon_landing/core/position_smoother.hpp"

#include <Eigen/Cholesky>

namespace beacon_landing {

void PositionSmoother::restart(double stamp, const Eigen::Vector3d& velocity, const Eigen::Matrix3d& velocity_covariance,
                               const Eigen::Vector3d& fix, const Eigen::Matrix3d& fix_covariance) {
  active_ = true;
  stamp_ = last_fix_stamp_ = stamp;
  outliers_in_a_row_ = 0;
  const bool velocity_known = velocity.allFinite() && velocity_covariance.allFinite();
  state_ << fix, (velocity_known ? velocity : Eigen::Vector3d::Zero());
  covariance_.setZero();
  covariance_.topLeftCorner<3, 3>() = fix_covariance;
  // Not knowing the velocity is a wide prior, not a zero one: the fixes take it from there.
  covariance_.bottomRightCorner<3, 3>() =
      velocity_known ? velocity_covariance : Eigen::Matrix3d(Eigen::Matrix3d::Identity() * 1e4);
}

bool PositionSmoother::predict(double stamp, const Eigen::Vector3d* acceleration) {
  const double dt = stamp - stamp_;
  if (!active_ || !(dt > 0.0) || dt > options_.max_gap_s) return false;
  stamp_ = stamp;
  // x' = F x + G a with F = [I dt*I; 0 I], G = [dt^2/2 I; dt I]; the white acceleration's
  // Q = q [dt^3/3 dt^2/2; dt^2/2 dt].
  const bool measured = acceleration != nullptr && acceleration->allFinite();
  state_.head<3>() += dt * state_.tail<3>();
  if (measured) {
    state_.head<3>() += 0.5 * dt * dt * *acceleration;
    state_.tail<3>() += dt * *acceleration;
  }
  Matrix6d f = Matrix6d::Identity();
  f.topRightCorner<3, 3>() = dt * Eigen::Matrix3d::Identity();
  covariance_ = f * covariance_ * f.transpose();
  const double q = measured ? options_.measured_acceleration_noise_m2ps3 : options_.acceleration_noise_m2ps3;
  covariance_.topLeftCorner<3, 3>().diagonal().array() += q * dt * dt * dt / 3.0 + options_.diffusion_m2ps * dt;
  covariance_.topRightCorner<3, 3>().diagonal().array() += q * dt * dt / 2.0;
  covariance_.bottomLeftCorner<3, 3>().diagonal().array() += q * dt * dt / 2.0;
  covariance_.bottomRightCorner<3, 3>().diagonal().array() += q * dt;
  return true;
}

bool PositionSmoother::coast(double stamp, const Eigen::Vector3d* acceleration) {
  if (!(stamp - last_fix_stamp_ <= options_.max_coast_s) || !predict(stamp, acceleration)) active_ = false;
  return active_;
}

void PositionSmoother::update(double stamp, const Eigen::Vector3d& velocity, const Eigen::Matrix3d& velocity_covariance,
                              const Eigen::Vector3d& fix, const Eigen::Matrix3d& fix_covariance,
                              const Eigen::Vector3d* acceleration) {
  if (!fix.allFinite() || !fix_covariance.allFinite() || !predict(stamp, acceleration)) {
    restart(stamp, velocity, velocity_covariance, fix, fix_covariance);
    return;
  }
  last_fix_stamp_ = stamp;
  // The fix observes the position: H = [I 0].
  const Eigen::Matrix3d innovation_covariance = covariance_.topLeftCorner<3, 3>() + fix_covariance;
  const Eigen::LLT<Eigen::Matrix3d> llt(innovation_covariance);
  if (llt.info() != Eigen::Success) {
    restart(stamp, velocity, velocity_covariance, fix, fix_covariance);
    return;
  }
  const Eigen::Vector3d innovation = fix - state_.head<3>();
  const double mahalanobis_sq = innovation.dot(llt.solve(innovation));
  if (mahalanobis_sq > options_.gate_sigma * options_.gate_sigma) {
    if (++outliers_in_a_row_ >= options_.restart_after_outliers)
      restart(stamp, velocity, velocity_covariance, fix, fix_covariance);
    return;  // coast on the prediction, its covariance grown
  }
  outliers_in_a_row_ = 0;
  const Eigen::Matrix<double, 6, 3> cross = covariance_.leftCols<3>();  // P H^T
  const Eigen::Matrix<double, 6, 3> gain = llt.solve(cross.transpose()).transpose();
  state_ += gain * innovation;
  covariance_ -= gain * cross.transpose();
  covariance_ = 0.5 * (covariance_ + covariance_.transpose());
}

}  // namespace beacon_landing
