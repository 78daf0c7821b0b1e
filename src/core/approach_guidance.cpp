#include "beacon_landing/core/approach_guidance.hpp"

#include <cmath>

#include "beacon_landing/core/geometry.hpp"

namespace beacon_landing {

namespace {

double sigmaAlong(const Eigen::Vector3d& gradient, const Eigen::Matrix3d& covariance) {
  return std::sqrt(std::max(0.0, gradient.dot(covariance * gradient)));
}

}  // namespace

bool GuidanceConfig::validate(std::string* error) const {
  if (!(glide_slope_deg > 0.0 && glide_slope_deg <= 15.0)) {
    *error = "guidance/glide_slope_deg must be in (0, 15] deg";
    return false;
  }
  if (!std::isfinite(aim_point_x_m)) {
    *error = "guidance/aim_point_x_m must be finite";
    return false;
  }
  if (!(localizer_x_m > aim_point_x_m) || !std::isfinite(localizer_x_m)) {
    *error = "guidance/localizer_x_m must lie beyond guidance/aim_point_x_m";
    return false;
  }
  if (!(min_angular_range_m > 0.0) || !std::isfinite(min_angular_range_m)) {
    *error = "guidance/min_angular_range_m must be positive";
    return false;
  }
  return true;
}

GuidanceResult computeApproachGuidance(const GuidanceConfig& config, const Eigen::Vector3d& position,
                                         const Eigen::Matrix3d& position_covariance) {
  const double x = position.x(), y = position.y(), z = position.z();
  const double tan_slope = std::tan(degToRad(config.glide_slope_deg));
  GuidanceResult g;
  g.along_track_distance_m = -x;
  g.along_track_sigma_m = std::sqrt(std::max(0.0, position_covariance(0, 0)));
  g.lateral_deviation_m = y;
  g.lateral_sigma_m = std::sqrt(std::max(0.0, position_covariance(1, 1)));
  const double to_aim_point = config.aim_point_x_m - x;
  g.glide_path_height_m = to_aim_point * tan_slope;
  g.height_above_glide_path_m = z - g.glide_path_height_m;
  g.height_above_glide_path_sigma_m = sigmaAlong(Eigen::Vector3d(tan_slope, 0.0, 1.0), position_covariance);

  g.angular_valid = to_aim_point >= config.min_angular_range_m;
  if (!g.angular_valid) return g;
  // Elevation from the aim point: atan2(z, a - x); azimuth from the localizer: atan2(y, L - x).
  const double elevation_range2 = to_aim_point * to_aim_point + z * z;
  g.glide_slope_deviation_deg = radToDeg(std::atan2(z, to_aim_point)) - config.glide_slope_deg;
  g.glide_slope_deviation_sigma_deg = radToDeg(sigmaAlong(
      Eigen::Vector3d(z / elevation_range2, 0.0, to_aim_point / elevation_range2), position_covariance));
  const double to_localizer = config.localizer_x_m - x;
  const double azimuth_range2 = to_localizer * to_localizer + y * y;
  g.localizer_deviation_deg = radToDeg(std::atan2(y, to_localizer));
  g.localizer_deviation_sigma_deg = radToDeg(sigmaAlong(
      Eigen::Vector3d(y / azimuth_range2, to_localizer / azimuth_range2, 0.0), position_covariance));
  return g;
}

}  // namespace beacon_landing
