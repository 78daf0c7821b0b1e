#include "beacon_landing/core/pose_hypotheses.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "beacon_landing/core/geometry.hpp"

namespace beacon_landing {

namespace {
// A ray must descend at least this steeply (per unit of horizontal travel) to hit the runway
// plane within a few kilometres; flatter rays are sky or horizon.
constexpr double kMinDescent = 0.002;
// Two lights closer than this in the level frame give an ill-conditioned height.
constexpr double kMinSlopeSeparation = 1e-4;
}  // namespace

PoseHypothesisGenerator::PoseHypothesisGenerator(int max_lights, int max_hypotheses)
    : max_lights_(max_lights), max_hypotheses_(max_hypotheses) {}

void PoseHypothesisGenerator::setGeometry(const CameraModel& camera, const Eigen::Isometry3d& base_to_camera,
                                          const std::vector<Eigen::Vector2d>& beacons) {
  camera_ = &camera;
  base_to_camera_ = base_to_camera;
  beacons_ = beacons;
}

void PoseHypothesisGenerator::generate(const std::vector<Eigen::Vector2d>& lights, double roll, double pitch,
                                       const HypothesisGate& gate, const BeaconLikelihood& likelihood,
                                       const NearestLightField& field, const LikelihoodParameters& parameters,
                                       std::vector<PoseHypothesis>* hypotheses) {
  hypotheses->clear();
  if (camera_ == nullptr || beacons_.size() < 2) return;
  // Rays of the lights in the level frame (the base frame rotated by its yaw only), as the
  // horizontal offset per metre of drop: a light at height h above the plane lies at c + h * s.
  const Eigen::Matrix3d level_from_camera = rotationFromYawPitchRoll(0.0, pitch, roll) * base_to_camera_.linear();
  const Eigen::Matrix3d k_inv = camera_->K().inverse();
  const int light_count = std::min<int>(max_lights_, static_cast<int>(lights.size()));
  ground_slopes_.resize(static_cast<size_t>(light_count));
  std::vector<bool> descends(static_cast<size_t>(light_count));
  for (int i = 0; i < light_count; ++i) {
    const Eigen::Vector3d ray = level_from_camera * (k_inv * Eigen::Vector3d(lights[i].x(), lights[i].y(), 1.0));
    descends[i] = -ray.z() > kMinDescent * ray.head<2>().norm();
    ground_slopes_[i] = descends[i] ? Eigen::Vector2d(ray.head<2>() / -ray.z()) : Eigen::Vector2d::Zero();
  }
  const Eigen::Vector3d camera_offset_level = rotationFromYawPitchRoll(0.0, pitch, roll) * base_to_camera_.translation();

  std::vector<PoseHypothesis> raw;
  for (int i = 0; i < light_count; ++i) {
    for (int j = i + 1; j < light_count; ++j) {
      if (!descends[i] || !descends[j]) continue;
      const Eigen::Vector2d ds = ground_slopes_[j] - ground_slopes_[i];
      const double ds_norm = ds.norm();
      if (ds_norm < kMinSlopeSeparation) continue;
      for (size_t a = 0; a < beacons_.size(); ++a) {
        for (size_t b = 0; b < beacons_.size(); ++b) {
          if (a == b) continue;
          const Eigen::Vector2d db = beacons_[b] - beacons_[a];
          const double height = db.norm() / ds_norm;  // of the camera above the plane
          const double yaw = std::atan2(db.y(), db.x()) - std::atan2(ds.y(), ds.x());
          const Eigen::Rotation2Dd rz(yaw);
          const Eigen::Vector2d camera_xy = beacons_[a] - rz * (height * ground_slopes_[i]);
          PoseHypothesis h;
          h.yaw = wrapAngle(yaw);
          h.pitch = pitch;
          h.position.head<2>() = camera_xy - rz * camera_offset_level.head<2>();
          h.position.z() = height - camera_offset_level.z();
          if ((h.position.head<2>() - gate.center.head<2>()).norm() > gate.radius_xy_m ||
              std::abs(h.position.z() - gate.center.z()) > gate.radius_z_m ||
              std::abs(wrapAngle(h.yaw - gate.yaw)) > gate.radius_yaw_rad)
            continue;
          raw.push_back(h);
        }
      }
    }
  }
  if (raw.empty()) return;
  candidates_.resize(static_cast<int>(raw.size()));
  for (size_t k = 0; k < raw.size(); ++k) {
    candidates_.x[k] = raw[k].position.x();
    candidates_.y[k] = raw[k].position.y();
    candidates_.z[k] = raw[k].position.z();
    candidates_.yaw[k] = raw[k].yaw;
    // Scored at the attitude the rays were cast with.
    candidates_.roll_offset[k] = roll - likelihood.roll();
    candidates_.pitch_offset[k] = pitch - likelihood.pitch();
  }
  likelihood.accumulate(field, parameters, &candidates_);
  for (size_t k = 0; k < raw.size(); ++k) raw[k].log_likelihood = candidates_.log_weight[k];
  const size_t keep = std::min<size_t>(static_cast<size_t>(max_hypotheses_), raw.size());
  std::partial_sort(raw.begin(), raw.begin() + static_cast<long>(keep), raw.end(),
                    [](const PoseHypothesis& a, const PoseHypothesis& b) { return a.log_likelihood > b.log_likelihood; });
  hypotheses->assign(raw.begin(), raw.begin() + static_cast<long>(keep));
}

}  // namespace beacon_landing
