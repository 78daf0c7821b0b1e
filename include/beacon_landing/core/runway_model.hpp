#pragma once
/*! \file runway_model.hpp
 *  The known beacon layout. Beacons lie on the runway plane (z = 0) of the runway frame, whose
 *  origin is the landing point on the centreline, x along the landing direction, y left, z up.
 */

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

namespace beacon_landing {

struct RunwayModel {
  /*! True bearing of the landing direction, clockwise from north, radians. */
  double azimuth_rad = 0.0;
  /*! Beacon positions (x, y) in metres in the runway frame. */
  std::vector<Eigen::Vector2d> beacons;

  /*! False (with a reason) for an empty layout, non-finite coordinates or coincident beacons. */
  bool validate(std::string* error) const {
    if (beacons.empty()) {
      *error = "the beacon list is empty";
      return false;
    }
    for (size_t i = 0; i < beacons.size(); ++i) {
      if (!beacons[i].allFinite()) {
        *error = "beacon " + std::to_string(i) + " has a non-finite coordinate";
        return false;
      }
      for (size_t j = 0; j < i; ++j) {
        if ((beacons[i] - beacons[j]).norm() < 1e-3) {
          *error = "beacons " + std::to_string(j) + " and " + std::to_string(i) + " coincide";
          return false;
        }
      }
    }
    if (!std::isfinite(azimuth_rad)) {
      *error = "the runway azimuth is not finite";
      return false;
    }
    return true;
  }
};

}  // namespace beacon_landing
