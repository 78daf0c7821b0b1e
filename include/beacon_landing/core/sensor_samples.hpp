#pragma once
/*! \file sensor_samples.hpp
 *  The estimator core's inputs, already validated and expressed in the base frame by the
 *  adapters of the ROS layer (or by a test). Stamps are seconds on one clock.
 */

#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>

namespace beacon_landing {

/*! Attitude of the base frame in the ENU world frame, and the body rates. */
struct ImuSample {
  double stamp = 0.0;
  Eigen::Quaterniond orientation_enu_base = Eigen::Quaterniond::Identity();
  Eigen::Vector3d angular_velocity_base = Eigen::Vector3d::Zero();  // rad/s
  /*! Variance of roll and pitch, rad^2 (from the message's orientation covariance). */
  double roll_pitch_variance = 1e-5;
  /*! The accelerometer's specific force (acceleration minus gravity), m/s^2, when the IMU gives
   *  one (sensor_msgs: linear_acceleration_covariance[0] != -1). */
  bool has_specific_force = false;
  Eigen::Vector3d specific_force_base = Eigen::Vector3d::Zero();
};

/*! One altimeter range along the +x axis of the sensor frame (sensor_msgs/Range semantics). */
struct RangeSample {
  double stamp = 0.0;
  double range = 0.0;  // metres, finite and inside [min_range, max_range]
  Eigen::Isometry3d base_to_sensor = Eigen::Isometry3d::Identity();  // pose of the sensor in base
};

/*! Magnetic field rotated into the base frame (tesla; only its direction is used). */
struct MagneticSample {
  double stamp = 0.0;
  Eigen::Vector3d field_base = Eigen::Vector3d::Zero();
};

/*! A grey image without ownership: 8 or 16 bits per pixel, rows \p step bytes apart. */
struct GreyImageView {
  const std::uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
  std::size_t step = 0;
  int bits_per_pixel = 8;  // 8 or 16
  double stamp = 0.0;
};

}  // namespace beacon_landing
