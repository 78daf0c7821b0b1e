#include "beacon_landing/core/prior_track.hpp"

#include <algorithm>
#include <cmath>

#include "beacon_landing/core/geometry.hpp"

namespace beacon_landing {

void PriorTrack::start(const Eigen::Vector3d& position, double yaw, const Eigen::Vector4d& sigma) {
  start_.position = position;
  start_.yaw = yaw;
  start_.sigma = sigma;
  yaw_change_ = 0.0;
  anchor_stamp_ = -1.0;
  elapsed_s_ = 0.0;
}

void PriorTrack::advance(double stamp, double yaw_change) {
  if (anchor_stamp_ < 0.0) anchor_stamp_ = stamp;
  elapsed_s_ = std::max(0.0, stamp - anchor_stamp_);
  yaw_change_ = wrapAngle(yaw_change_ + yaw_change);
}

PriorPose PriorTrack::now(const FilterConfig& f) const {
  const double track = degToRad(f.initial_track_deg);
  const double climb = degToRad(f.initial_climb_deg);
  const double travelled = f.initial_speed_mps * elapsed_s_;
  PriorPose p;
  p.position = start_.position + travelled * Eigen::Vector3d(std::cos(climb) * std::cos(track),
                                                             std::cos(climb) * std::sin(track), std::sin(climb));
  p.yaw = wrapAngle(start_.yaw + yaw_change_);
  // Along the track the speed's uncertainty adds up, across it the track's, vertically the climb's.
  const double along = std::hypot(start_.sigma(0), f.initial_speed_sigma_mps * elapsed_s_);
  const double across = std::hypot(start_.sigma(1), travelled * degToRad(f.initial_track_sigma_deg));
  const double horizontal = std::max(along, across);
  p.sigma << horizontal, horizontal, std::hypot(start_.sigma(2), travelled * degToRad(f.initial_climb_sigma_deg)),
      std::hypot(start_.sigma(3), degToRad(f.yaw_noise_deg) * std::sqrt(elapsed_s_));
  return p;
}

}  // namespace beacon_landing
