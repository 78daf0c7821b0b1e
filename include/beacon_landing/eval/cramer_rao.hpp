#pragma once
/*! \file cramer_rao.hpp
 *  The Cramer-Rao lower bound of one frame: the best position accuracy any unbiased estimator
 *  could reach from that frame's beacon image points alone, given the detector's centroid noise
 *  and the camera.
 *
 *  Model. State: the base pose in the runway frame, (x, y, z, yaw, pitch, roll) with
 *  R = Rz(yaw) Ry(pitch) Rx(roll) (core/geometry.hpp). Each beacon b in front of the camera whose
 *  ideal pixel lies inside the image contributes J_b^T J_b / sigma^2, J_b the 2x6 Jacobian of its
 *  ideal-pixel projection K * (camera <- runway) * b with respect to the state (central
 *  differences), sigma the centroid noise per image axis. Roll and pitch carry the IMU's prior
 *  (the estimator's filter/attitude_sigma_deg, 0.5 deg: its refinement corrects the IMU's roll and
 *  pitch within that prior), so the bound charges the estimator with neither fully known nor fully
 *  free attitude; yaw and position are free (the magnetometer's 5 deg and the INS prior are far
 *  weaker than the beacons). Bound = sqrt(trace of the position block of F^-1).
 *
 *  Noise in raw pixels is taken as noise in ideal pixels (the default camera's distortion changes
 *  the scale by about 1% at the image corners).
 *
 *  It is a single-frame bound: a filter that integrates frames through a motion model can beat
 *  it, and temporally correlated errors (turbulence, IMU offsets) are not in it.
 */

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "beacon_landing/core/camera_model.hpp"

namespace beacon_landing {
namespace eval {

/*! The BeaconDetector's centroid noise on the simulator's default scenario, per image axis, raw
 *  pixels: the standard deviation over all beacon-detection pairs of two full default approaches
 *  (test/eval/test_centroid_noise.cpp measures it and fails when it drifts from this value). */
constexpr double kMeasuredCentroidSigmaPx = 0.08;

struct CramerRaoOptions {
  double centroid_sigma_px = kMeasuredCentroidSigmaPx;
  /*! Prior sigma on roll and pitch, radians. 0: roll and pitch known exactly (4-DoF bound);
   *  infinity: no prior (6-DoF from the beacons alone). */
  double attitude_prior_sigma_rad = 0.5 * 3.14159265358979323846 / 180.0;
};

struct CramerRaoBound {
  int beacons_used = 0;  // in front of the camera and inside the image
  /*! sqrt(trace of the position block of F^-1), metres; empty when F is singular (too few beacons). */
  std::optional<double> position_m;
  /*! F^-1 in the state order (x, y, z, yaw, pitch, roll), when it exists. */
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
};

/*! The bound for the base pose (\p position, \p orientation: base in the runway frame) seeing the
 *  \p beacons (runway frame) through \p camera mounted at \p base_to_camera (pose of the optical
 *  frame in base). */
CramerRaoBound cramerRaoBound(const CameraModel& camera, const Eigen::Isometry3d& base_to_camera,
                              const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation,
                              const std::vector<Eigen::Vector3d>& beacons, const CramerRaoOptions& options);

}  // namespace eval
}  // namespace beacon_landing
