#pragma once
/*! \file mounts.hpp
 *  Sensor mounts on the airframe and the site's frames, as rigid transforms.
 */

#include <Eigen/Geometry>

#include "beacon_landing/core/geometry.hpp"
#include "beacon_landing/sim/scenario.hpp"

namespace beacon_landing {
namespace sim {

/*! Pose of a sensor frame in base_link. */
inline Eigen::Isometry3d baseFromMount(const Mount& mount) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rotationFromYawPitchRoll(degToRad(mount.rpy_deg.z()), degToRad(mount.rpy_deg.y()),
                                        degToRad(mount.rpy_deg.x()));
  t.translation() = mount.xyz_m;
  return t;
}

/*! Pose of the camera's optical frame (z forward, x right, y down) in base_link, for a camera
 *  whose x-forward body is mounted as \p mount. */
inline Eigen::Isometry3d baseFromCameraOptical(const Mount& mount) {
  Eigen::Matrix3d body_from_optical;
  body_from_optical << 0, 0, 1,  //
      -1, 0, 0,                  //
      0, -1, 0;
  Eigen::Isometry3d t = baseFromMount(mount);
  t.linear() = t.linear() * body_from_optical;
  return t;
}

/*! Rotation of the runway frame in ENU. */
inline Eigen::Matrix3d enuFromRunway(const SiteConfig& site) {
  return enuToRunwayRotation(degToRad(site.runway_azimuth_deg)).transpose();
}

}  // namespace sim
}  // namespace beacon_landing
