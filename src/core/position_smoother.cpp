#include "beacon_landing/core/position_smoother.hpp"

#include <Eigen/Cholesky>

namespace beacon_landing {

void PositionSmoother::restart(double stamp, const Eigen::Vector3d& fix, const Eigen::Matrix3d& fix_covariance) {
  active_ = true;
  stamp_ = stamp;
  outliers_in_a_row_ = 0;
  position_ = fix;
  covariance_ = fix_covariance;
}

void PositionSmoother::update(double stamp, const Eigen::Vector3d& velocity, const Eigen::Matrix3d& velocity_covariance,
                              const Eigen::Vector3d& fix, const Eigen::Matrix3d& fix_covariance) {
  const double dt = stamp - stamp_;
  if (!active_ || !(dt > 0.0) || dt > options_.max_gap_s || !fix.allFinite() || !fix_covariance.allFinite()) {
    restart(stamp, fix, fix_covariance);
    return;
  }
  stamp_ = stamp;
  position_ += velocity * dt;
  covariance_ += velocity_covariance * (dt * dt) + Eigen::Matrix3d::Identity() * (options_.diffusion_m2ps * dt);

  const Eigen::Matrix3d innovation_covariance = covariance_ + fix_covariance;
  const Eigen::LLT<Eigen::Matrix3d> llt(innovation_covariance);
  if (llt.info() != Eigen::Success) {
    restart(stamp, fix, fix_covariance);
    return;
  }
  const Eigen::Vector3d innovation = fix - position_;
  const double mahalanobis_sq = innovation.dot(llt.solve(innovation));
  if (mahalanobis_sq > options_.gate_sigma * options_.gate_sigma) {
    if (++outliers_in_a_row_ >= options_.restart_after_outliers) restart(stamp, fix, fix_covariance);
    return;  // coast on the prediction, its covariance grown
  }
  outliers_in_a_row_ = 0;
  const Eigen::Matrix3d gain = llt.solve(covariance_).transpose();  // P S^-1 (both symmetric)
  position_ += gain * innovation;
  covariance_ = (Eigen::Matrix3d::Identity() - gain) * covariance_;
  covariance_ = 0.5 * (covariance_ + covariance_.transpose());
}

}  // namespace beacon_landing
