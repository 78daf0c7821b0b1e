#pragma once
/*! \file synthetic_scene.hpp
 *  Consistent synthetic input for the ROS-layer tests: a straight 3-degree approach along the
 *  runway, an upside-down IMU, a downward altimeter, a distorted forward camera and frames with
 *  a blurred bright dot where each beacon projects. Used by the pipeline gtest (no master) and
 *  by the rostests' input publisher, so both see the same world.
 */

#include <geometry_msgs/TransformStamped.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/Range.h>

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "beacon_landing/core/camera_model.hpp"
#include "beacon_landing/core/runway_model.hpp"

namespace beacon_landing {
namespace test {

class SyntheticScene {
 public:
  /*! \p runway: the layout and azimuth the estimator is configured with. */
  SyntheticScene(const RunwayModel& runway, const std::string& base_frame);

  /*! True pose of the base frame in the runway frame, \p t seconds into the approach. */
  Eigen::Isometry3d runwayToBase(double t) const;

  /*! The sensor mountings, for /tf_static (base -> camera, imu, altimeter). */
  std::vector<geometry_msgs::TransformStamped> staticTransforms() const;

  sensor_msgs::CameraInfo cameraInfo(const ros::Time& stamp) const;
  sensor_msgs::Imu imu(double t, const ros::Time& stamp) const;
  sensor_msgs::Range altimeter(double t, const ros::Time& stamp) const;
  /*! mono8 frame with the visible beacons drawn. */
  sensor_msgs::Image image(double t, const ros::Time& stamp) const;

  /*! How many beacons are in front of the camera and inside the frame at \p t. */
  int visibleBeacons(double t) const;

  static constexpr const char* kCameraFrame = "synthetic_camera_optical";
  static constexpr const char* kImuFrame = "synthetic_imu";
  static constexpr const char* kAltimeterFrame = "synthetic_altimeter";

 private:
  std::vector<Eigen::Vector2d> projectedBeacons(double t) const;

  RunwayModel runway_;
  std::string base_frame_;
  CameraModel camera_;
  Eigen::Isometry3d base_to_camera_;
  Eigen::Isometry3d base_to_imu_;
  Eigen::Isometry3d base_to_altimeter_;
};

}  // namespace test
}  // namespace beacon_landing
