#pragma once
// Builders shared by the scorer's tests: truth and estimates with exactly known offsets.

#include <Eigen/Geometry>

#include "beacon_landing/core/geometry.hpp"
#include "beacon_landing/eval/trajectory.hpp"

namespace beacon_landing {
namespace eval {
namespace fixtures {

/*! Roll, pitch, yaw in radians. */
inline Eigen::Quaterniond attitude(const Eigen::Vector3d& roll_pitch_yaw) {
  return Eigen::Quaterniond(
      rotationFromYawPitchRoll(roll_pitch_yaw.z(), roll_pitch_yaw.y(), roll_pitch_yaw.x()));
}

inline TruthSample truthAt(double stamp, const Eigen::Vector3d& position,
                           const Eigen::Vector3d& roll_pitch_yaw = Eigen::Vector3d::Zero()) {
  TruthSample sample;
  sample.stamp = stamp;
  sample.position = position;
  sample.orientation = attitude(roll_pitch_yaw);
  return sample;
}

/*! An estimate with an isotropic position sigma of \p sigma_m. */
inline EstimateSample estimateAt(double stamp, const Eigen::Vector3d& position,
                                 const Eigen::Vector3d& roll_pitch_yaw = Eigen::Vector3d::Zero(),
                                 EstimatorState state = EstimatorState::kTracking, double sigma_m = 1.0) {
  EstimateSample sample;
  sample.result.stamp = stamp;
  sample.result.state = state;
  sample.result.pose.position = position;
  sample.result.pose.orientation = attitude(roll_pitch_yaw);
  sample.result.pose.covariance.setIdentity();
  sample.result.pose.covariance.topLeftCorner<3, 3>() *= sigma_m * sigma_m;
  return sample;
}

}  // namespace fixtures
}  // namespace eval
}  // namespace beacon_landing
