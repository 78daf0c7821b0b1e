#pragma once
/*! \file prior_track.hpp
 *  The INS prior carried forward by the prior motion (speed, track and climb of FilterConfig).
 *  Far out only a few lights are detectable and the likelihood is nearly flat along the runway:
 *  the cloud can wander hundreds of metres away, trading distance for an attitude offset. Where
 *  the aircraft may be is still what the prior said, moved on by the nominal motion with its
 *  uncertainty grown: an acquisition that fails starts again from there, not from where the
 *  cloud wandered to.
 */

#include <Eigen/Core>

#include "beacon_landing/core/estimator_config.hpp"

namespace beacon_landing {

/*! Where the prior puts the aircraft now: position, yaw, and sigmas of x, y, z and yaw (x and y
 *  alike, the larger of the along- and cross-track spreads). */
struct PriorPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  Eigen::Vector4d sigma = Eigen::Vector4d::Zero();
};

class PriorTrack {
 public:
  /*! A new prior (x, y, z, yaw and their sigmas); it applies from the next advance()'s stamp. */
  void start(const Eigen::Vector3d& position, double yaw, const Eigen::Vector4d& sigma);

  /*! Moves the prior to \p stamp; the first call after start() anchors it there. \p yaw_change
   *  is the IMU's, as the particles get it. */
  void advance(double stamp, double yaw_change);

  /*! The prior at the last advance()'s stamp, moved on by the prior motion of \p motion. */
  PriorPose now(const FilterConfig& motion) const;

 private:
  PriorPose start_;
  double yaw_change_ = 0.0;
  double anchor_stamp_ = -1.0;
  double elapsed_s_ = 0.0;
};

}  // namespace beacon_landing
