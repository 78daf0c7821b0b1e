#include "beacon_landing/ros/vision_pose_bridge.hpp"

#include <tf2_eigen/tf2_eigen.h>

#include "beacon_landing/core/geometry.hpp"

namespace beacon_landing {

Eigen::Isometry3d mapFromRunway(double runway_azimuth_rad, const Eigen::Vector3d& landing_point_in_map) {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.linear() = enuToRunwayRotation(runway_azimuth_rad).transpose();
  transform.translation() = landing_point_in_map;
  return transform;
}

geometry_msgs::PoseWithCovarianceStamped toMapFrame(const geometry_msgs::PoseWithCovarianceStamped& estimate,
                                                    const Eigen::Isometry3d& map_from_runway,
                                                    const std::string& map_frame) {
  Eigen::Isometry3d runway_from_base;
  tf2::fromMsg(estimate.pose.pose, runway_from_base);
  geometry_msgs::PoseWithCovarianceStamped out;
  out.header = estimate.header;
  out.header.frame_id = map_frame;
  out.pose.pose = tf2::toMsg(map_from_runway * runway_from_base);

  // ROS pose covariances are in the parent frame for both blocks (position, then rotation about
  // the parent's fixed axes), so one block-diagonal rotation maps them.
  Eigen::Matrix<double, 6, 6> rotation = Eigen::Matrix<double, 6, 6>::Zero();
  rotation.topLeftCorner<3, 3>() = rotation.bottomRightCorner<3, 3>() = map_from_runway.linear();
  using RowMajor6 = Eigen::Matrix<double, 6, 6, Eigen::RowMajor>;
  const RowMajor6 covariance = Eigen::Map<const RowMajor6>(estimate.pose.covariance.data());
  Eigen::Map<RowMajor6>(out.pose.covariance.data()) = rotation * covariance * rotation.transpose();
  return out;
}

}  // namespace beacon_landing
