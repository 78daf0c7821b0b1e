#pragma once
/*! \file geometry.hpp
 *  Frame conventions and small rotation helpers shared by the estimator, the simulator and the
 *  scorer.
 *
 *  Frames (all right-handed):
 *  - runway: origin at the landing point on the centreline, x along the landing direction,
 *    y to the left, z up.
 *  - ENU world (REP-103): x east, y north, z up; ENU yaw 0 points east, counter-clockwise positive.
 *  - base (REP-103 body): x forward, y left, z up. Attitude is yaw-pitch-roll (Z-Y-X):
 *    R = Rz(yaw) * Ry(pitch) * Rx(roll); positive pitch lowers the nose in this FLU convention.
 *  - camera optical: z forward, x right, y down.
 */

#include <Eigen/Geometry>
#include <cmath>

namespace beacon_landing {

constexpr double kPi = 3.14159265358979323846;
/*! Standard gravity, m/s^2: what an accelerometer at rest reads, up to the local variation. */
constexpr double kStandardGravity = 9.80665;

inline constexpr double degToRad(double deg) { return deg * kPi / 180.0; }
inline constexpr double radToDeg(double rad) { return rad * 180.0 / kPi; }

/*! Wraps an angle to (-pi, pi]. */
inline double wrapAngle(double a) {
  if (a > -kPi && a <= kPi) return a;  // the common case, without fmod's cost
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

/*! Rotation of the body in its parent frame from Z-Y-X Euler angles. */
inline Eigen::Matrix3d rotationFromYawPitchRoll(double yaw, double pitch, double roll) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

/*! Z-Y-X Euler angles of a rotation; pitch in [-pi/2, pi/2]. */
struct YawPitchRoll {
  double yaw = 0.0;
  double pitch = 0.0;
  double roll = 0.0;
};

inline YawPitchRoll yawPitchRollFromRotation(const Eigen::Matrix3d& r) {
  YawPitchRoll e;
  e.pitch = std::asin(std::max(-1.0, std::min(1.0, -r(2, 0))));
  e.yaw = std::atan2(r(1, 0), r(0, 0));
  e.roll = std::atan2(r(2, 1), r(2, 2));
  return e;
}

/*! ENU yaw of the runway's x axis, from its true bearing (clockwise from north). */
inline double runwayAxisEnuYaw(double runway_azimuth_rad) { return kPi / 2.0 - runway_azimuth_rad; }

/*! Rotation taking ENU vectors into the runway frame (a pure yaw, both frames are z-up). */
inline Eigen::Matrix3d enuToRunwayRotation(double runway_azimuth_rad) {
  return Eigen::AngleAxisd(-runwayAxisEnuYaw(runway_azimuth_rad), Eigen::Vector3d::UnitZ())
      .toRotationMatrix();
}

}  // namespace beacon_landing
