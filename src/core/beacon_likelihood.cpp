#include "beacon_landing/core/beacon_likelihood.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "beacon_landing/core/geometry.hpp"

namespace beacon_landing {

namespace {
// A beacon closer to the camera plane than this is treated as behind it: the projection of a
// point at the camera's own depth is numerically meaningless.
constexpr double kMinDepthM = 0.2;

inline double robustCost(double d, double p, double q) {
  return q == 1.0 ? d / (d + p) : d / std::pow(d + p, q);
}
}  // namespace

void BeaconLikelihood::prepare(const CameraModel& camera, const Eigen::Isometry3d& base_to_camera,
                               double roll, double pitch) {
  camera_ = &camera;
  const Eigen::Matrix3d r_pr = rotationFromYawPitchRoll(0.0, pitch, roll);
  k_times_m_ = camera.K() * base_to_camera.linear().transpose() * r_pr.transpose();
  camera_offset_ = r_pr * base_to_camera.translation();
}

Eigen::Matrix3d BeaconLikelihood::homography(double x, double y, double z, double yaw) const {
  // Camera point of beacon b: K M Rz(-yaw) (b - T) - K M a, with b = (bx, by, 0).
  const double c = std::cos(yaw), s = std::sin(yaw);
  Eigen::Matrix3d g;
  g << c, s, -(c * x + s * y) - camera_offset_.x(),  //
      -s, c, (s * x - c * y) - camera_offset_.y(),   //
      0.0, 0.0, -z - camera_offset_.z();
  return k_times_m_ * g;
}

void BeaconLikelihood::accumulate(const NearestLightField& field, const LikelihoodParameters& lp,
                                  ParticleSet* particles) const {
  const double cap = field.cap();
  const double unseen_cost = robustCost(cap, lp.p_px, lp.q);
  // The reverse term covers the strongest lights only (one bit each); the field is built from
  // the strongest first, so these are lights 0..63.
  const int claimable = std::min(field.lightCount(), 64);
  const double radius_sq = lp.match_radius_px * lp.match_radius_px;
  const int n = particles->size();
  const size_t beacon_count = beacons_.size();
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix3d h =
        homography(particles->x[i], particles->y[i], particles->z[i], particles->yaw[i]);
    double cost = 0.0;
    std::uint64_t claimed = 0;
    for (size_t b = 0; b < beacon_count; ++b) {
      const double bx = beacons_[b].x(), by = beacons_[b].y();
      const double w = h(2, 0) * bx + h(2, 1) * by + h(2, 2);
      if (w < kMinDepthM) {
        cost += unseen_cost;
        continue;
      }
      const double inv_w = 1.0 / w;
      const double u = (h(0, 0) * bx + h(0, 1) * by + h(0, 2)) * inv_w;
      const double v = (h(1, 0) * bx + h(1, 1) * by + h(1, 2)) * inv_w;
      if (!camera_->idealIsInImage(u, v)) {
        cost += unseen_cost;
        continue;
      }
      int light;
      const double d_sq = field.nearestSquared(u, v, &light);
      cost += robustCost(std::sqrt(d_sq), lp.p_px, lp.q);
      // Branch-free: whether a beacon claims its light is data-dependent and mispredicts, and a
      // mispredicted branch here would wait for the square root and the division above.
      const bool claims = (d_sq <= radius_sq) & (static_cast<unsigned>(light) < 64u);
      claimed |= std::uint64_t{claims} << (static_cast<unsigned>(light) & 63u);
    }
    const int unexplained = claimable - __builtin_popcountll(claimed);
    particles->log_weight[i] -= lp.gain * (cost + lp.unexplained_light_cost * unexplained);
  }
}

void BeaconLikelihood::project(const Eigen::Vector3d& position, double yaw,
                               std::vector<Eigen::Vector2d>* ideal, std::vector<bool>* visible) const {
  const Eigen::Matrix3d h = homography(position.x(), position.y(), position.z(), yaw);
  ideal->resize(beacons_.size());
  visible->resize(beacons_.size());
  for (size_t b = 0; b < beacons_.size(); ++b) {
    const Eigen::Vector3d p = h * Eigen::Vector3d(beacons_[b].x(), beacons_[b].y(), 1.0);
    const bool in_front = p.z() >= kMinDepthM;
    (*ideal)[b] = in_front ? Eigen::Vector2d(p.head<2>() / p.z()) : Eigen::Vector2d(-1e9, -1e9);
    (*visible)[b] = in_front && camera_->idealIsInImage((*ideal)[b].x(), (*ideal)[b].y());
  }
}

BeaconMatch BeaconLikelihood::match(const NearestLightField& field, const Eigen::Vector3d& position,
                                    double yaw, double match_radius_px) const {
  std::vector<Eigen::Vector2d>& ideal = match_ideal_;
  std::vector<bool>& visible = match_visible_;
  project(position, yaw, &ideal, &visible);
  BeaconMatch m;
  double sum = 0.0;
  for (size_t b = 0; b < ideal.size(); ++b) {
    if (!visible[b]) continue;
    ++m.visible;
    const double d = field.distance(ideal[b].x(), ideal[b].y());
    if (d <= match_radius_px) {
      ++m.matched;
      sum += d;
    }
  }
  m.mean_matched_distance_px = m.matched > 0 ? sum / m.matched : 0.0;
  return m;
}

}  // namespace beacon_landing
