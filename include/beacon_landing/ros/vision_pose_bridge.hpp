#pragma once
/*! \file vision_pose_bridge.hpp
 *  The estimate (runway frame) as an autopilot's external-vision pose (an ENU local frame,
 *  "map"), what mavros's vision_pose plugin consumes on /mavros/vision_pose/pose_cov. The runway
 *  frame is the ENU frame turned by the runway's ENU yaw (90 deg - azimuth) about z and shifted
 *  to the landing point, so position, orientation and covariance all rotate by the same yaw.
 */

#include <geometry_msgs/PoseWithCovarianceStamped.h>

#include <Eigen/Geometry>
#include <string>

namespace beacon_landing {

/*! Pose of the runway frame in the map frame: rotation by the ENU yaw of the landing direction
 *  (\p runway_azimuth_rad: true heading, clockwise from north), origin at \p landing_point_in_map. */
Eigen::Isometry3d mapFromRunway(double runway_azimuth_rad, const Eigen::Vector3d& landing_point_in_map);

/*! \p estimate re-expressed in the map frame: position and orientation transformed, the 6x6
 *  covariance rotated (both its translational and its rotational blocks), stamp kept. */
geometry_msgs::PoseWithCovarianceStamped toMapFrame(const geometry_msgs::PoseWithCovarianceStamped& estimate,
                                                    const Eigen::Isometry3d& map_from_runway,
                                                    const std::string& map_frame);

}  // namespace beacon_landing
