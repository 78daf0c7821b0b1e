#include "beacon_landing/eval/cramer_rao.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "beacon_landing/core/geometry.hpp"

namespace beacon_landing {
namespace eval {
namespace {

using State = Eigen::Matrix<double, 6, 1>;  // x, y, z, yaw, pitch, roll

/*! Optical frame <- runway for the state. */
Eigen::Isometry3d cameraFromRunway(const State& s, const Eigen::Isometry3d& base_to_camera) {
  Eigen::Isometry3d runway_from_base = Eigen::Isometry3d::Identity();
  runway_from_base.linear() = rotationFromYawPitchRoll(s(3), s(4), s(5));
  runway_from_base.translation() = s.head<3>();
  return (runway_from_base * base_to_camera).inverse();
}

Eigen::Vector2d idealPixel(const CameraModel& camera, const Eigen::Vector3d& p) {
  const Eigen::Vector3d h = camera.K() * p;
  return h.head<2>() / h.z();
}

}  // namespace

CramerRaoBound cramerRaoBound(const CameraModel& camera, const Eigen::Isometry3d& base_to_camera,
                              const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation,
                              const std::vector<Eigen::Vector3d>& beacons, const CramerRaoOptions& options) {
  CramerRaoBound bound;
  const YawPitchRoll ypr = yawPitchRollFromRotation(orientation.normalized().toRotationMatrix());
  State state;
  state << position, ypr.yaw, ypr.pitch, ypr.roll;
  const Eigen::Isometry3d camera_from_runway = cameraFromRunway(state, base_to_camera);

  // Central-difference steps: truncation error ~ (step / range)^2, negligible at >= 1 m.
  const double steps[6] = {1e-3, 1e-3, 1e-3, 1e-6, 1e-6, 1e-6};
  Eigen::Isometry3d plus[6], minus[6];
  for (int i = 0; i < 6; ++i) {
    State d = State::Zero();
    d(i) = steps[i];
    plus[i] = cameraFromRunway(state + d, base_to_camera);
    minus[i] = cameraFromRunway(state - d, base_to_camera);
  }

  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();
  const double inv_var = 1.0 / (options.centroid_sigma_px * options.centroid_sigma_px);
  for (const Eigen::Vector3d& beacon : beacons) {
    const Eigen::Vector3d p = camera_from_runway * beacon;
    if (p.z() <= 1e-6) continue;
    const Eigen::Vector2d pixel = idealPixel(camera, p);
    if (!camera.idealIsInImage(pixel.x(), pixel.y())) continue;
    Eigen::Matrix<double, 2, 6> jacobian;
    bool usable = true;
    for (int i = 0; i < 6; ++i) {
      const Eigen::Vector3d pp = plus[i] * beacon, pm = minus[i] * beacon;
      if (pp.z() <= 1e-6 || pm.z() <= 1e-6) usable = false;
      jacobian.col(i) = (idealPixel(camera, pp) - idealPixel(camera, pm)) / (2.0 * steps[i]);
    }
    if (!usable) continue;
    ++bound.beacons_used;
    information += inv_var * jacobian.transpose() * jacobian;
  }

  // Roll and pitch: the IMU's prior, exactly known, or free.
  const double prior = options.attitude_prior_sigma_rad;
  const bool known_attitude = prior <= 0.0;
  if (!known_attitude && std::isfinite(prior)) {
    information(4, 4) += 1.0 / (prior * prior);
    information(5, 5) += 1.0 / (prior * prior);
  }
  const int n = known_attitude ? 4 : 6;
  const Eigen::MatrixXd f = information.topLeftCorner(n, n);
  // Scale to unit diagonal before judging the rank: metres and radians differ by orders.
  const Eigen::VectorXd diagonal = f.diagonal();
  if ((diagonal.array() <= 0.0).any()) return bound;
  const Eigen::VectorXd scale = diagonal.cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd scaled = scale.asDiagonal() * f * scale.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(scaled);
  if (eigen.info() != Eigen::Success || eigen.eigenvalues().minCoeff() < 1e-10 * eigen.eigenvalues().maxCoeff()) {
    return bound;
  }
  const Eigen::MatrixXd inverse_scaled =
      eigen.eigenvectors() * eigen.eigenvalues().cwiseInverse().asDiagonal() * eigen.eigenvectors().transpose();
  const Eigen::MatrixXd covariance = scale.asDiagonal() * inverse_scaled * scale.asDiagonal();
  bound.covariance.topLeftCorner(n, n) = covariance;
  bound.position_m = std::sqrt(covariance.topLeftCorner<3, 3>().trace());
  return bound;
}

}  // namespace eval
}  // namespace beacon_landing
