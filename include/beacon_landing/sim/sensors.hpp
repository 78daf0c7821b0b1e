#pragma once
/*! \file sensors.hpp
 *  The inertial and auxiliary sensors, sampled from the true trajectory with seeded errors.
 *  Each reading is expressed in its own sensor frame, as the ROS message will carry it.
 */

#include <Eigen/Geometry>
#include <cstdint>

#include "beacon_landing/core/fast_random.hpp"
#include "beacon_landing/sim/scenario.hpp"
#include "beacon_landing/sim/trajectory.hpp"

namespace beacon_landing {
namespace sim {

/*! sensor_msgs/Imu content: attitude of imu_link in ENU (REP-103/145), rates and specific force
 *  in imu_link, and the diagonal covariances. */
struct ImuReading {
  Eigen::Quaterniond orientation_enu = Eigen::Quaterniond::Identity();
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();     // rad/s
  Eigen::Vector3d linear_acceleration = Eigen::Vector3d::Zero();  // m/s^2, specific force
  Eigen::Vector3d orientation_variance = Eigen::Vector3d::Zero(); // roll, pitch, yaw, rad^2
  double angular_velocity_variance = 0.0;
  double linear_acceleration_variance = 0.0;
};

/*! sensor_msgs/Range content: distance along +x of altimeter_link (pointing down). */
struct RangeReading {
  double range = 0.0;  // +inf beyond max_range, -inf below min_range (REP 117)
  double min_range = 0.0, max_range = 0.0, field_of_view = 0.0;  // m, m, rad
};

/*! sensor_msgs/MagneticField content in mag_link. */
struct MagneticReading {
  Eigen::Vector3d field_t = Eigen::Vector3d::Zero();
  double variance = 0.0;  // tesla^2, each axis
};

/*! An attitude-and-heading IMU: its yaw carries a constant bias and a slow drift, roll and pitch
 *  a small constant error, the gyro a bias and white noise. */
class ImuSimulator {
 public:
  ImuSimulator(const ImuConfig& config, const SiteConfig& site, std::uint64_t seed);
  ImuReading read(const TrajectoryState& state);

 private:
  ImuConfig config_;
  Eigen::Matrix3d enu_from_runway_;
  Eigen::Isometry3d base_from_imu_;
  Eigen::Vector3d tilt_error_rad_;  // about imu_link's x and y
  Eigen::Vector3d gyro_bias_;
  Eigen::Vector3d accel_bias_;
  FastRandom random_;
};

/*! A downward range finder over the flat runway plane, with noise and spurious returns. */
class AltimeterSimulator {
 public:
  AltimeterSimulator(const AltimeterConfig& config, std::uint64_t seed);
  RangeReading read(const TrajectoryState& state);

 private:
  AltimeterConfig config_;
  Eigen::Isometry3d base_from_altimeter_;
  FastRandom random_;
};

/*! A magnetometer in the Earth's field of the site (inclination, declination), with a hard-iron
 *  offset and white noise. */
class MagnetometerSimulator {
 public:
  MagnetometerSimulator(const MagnetometerConfig& config, const SiteConfig& site, std::uint64_t seed);
  MagneticReading read(const TrajectoryState& state);
  /*! The Earth's field in ENU, tesla. */
  const Eigen::Vector3d& fieldEnu() const { return field_enu_; }

 private:
  MagnetometerConfig config_;
  Eigen::Matrix3d enu_from_runway_;
  Eigen::Isometry3d base_from_magnetometer_;
  Eigen::Vector3d field_enu_;
  FastRandom random_;
};

}  // namespace sim
}  // namespace beacon_landing
