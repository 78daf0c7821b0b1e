#pragma once
/*! \file approach_guidance.hpp
 *  What a landing controller consumes, computed from the estimate: the along-track distance to
 *  the landing point, the deviation from the centreline, the height above the glide path, and the
 *  ILS-like angular deviations, each with its 1-sigma propagated from the position covariance
 *  (first order: sigma^2 = J P J^T with the gradient J of each quantity). ROS-free.
 *
 *  Runway frame: origin at the landing point on the centreline, x along the landing direction,
 *  y left, z up. The glide path is the line through the ground point (aim_point_x_m, 0, 0) rising
 *  at glide_slope_deg against the landing direction; the localizer is a virtual antenna on the
 *  centreline at localizer_x_m (beyond the stop end on a real ILS).
 */

#include <Eigen/Core>
#include <string>

namespace beacon_landing {

struct GuidanceConfig {
  double glide_slope_deg = 3.0;   // guidance/glide_slope_deg
  double aim_point_x_m = 0.0;     // guidance/aim_point_x_m: where the glide path meets the ground
  double localizer_x_m = 1000.0;  // guidance/localizer_x_m: virtual localizer antenna on the centreline
  /*! Angular deviations are reported only this far or further before the aim point (they
   *  diverge at it, as an ILS's do at its antennas). */
  double min_angular_range_m = 30.0;  // guidance/min_angular_range_m

  /*! False with the parameter's name when a value is out of its range. */
  bool validate(std::string* error) const;
};

struct GuidanceResult {
  double along_track_distance_m = 0.0;  // to the landing point, positive before it
  double along_track_sigma_m = 0.0;
  double lateral_deviation_m = 0.0;     // from the centreline, positive to the left
  double lateral_sigma_m = 0.0;
  double glide_path_height_m = 0.0;     // height of the glide path at the aircraft's x
  double height_above_glide_path_m = 0.0;  // positive above the glide path
  double height_above_glide_path_sigma_m = 0.0;
  /*! The angular deviations below are meaningful (far enough before the aim point). */
  bool angular_valid = false;
  double glide_slope_deviation_deg = 0.0;  // elevation angle seen from the aim point minus the slope; + above
  double glide_slope_deviation_sigma_deg = 0.0;
  double localizer_deviation_deg = 0.0;    // azimuth seen from the localizer; + left of the centreline
  double localizer_deviation_sigma_deg = 0.0;
};

/*! \p position and \p position_covariance: the base frame's origin in the runway frame. */
GuidanceResult computeApproachGuidance(const GuidanceConfig& config, const Eigen::Vector3d& position,
                                         const Eigen::Matrix3d& position_covariance);

}  // namespace beacon_landing
