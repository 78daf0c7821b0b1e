#include "beacon_landing/core/beacon_likelihood.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "beacon_landing/core/fast_sincos.hpp"
#include "beacon_landing/core/geometry.hpp"
#include "beacon_landing/core/particle_scoring.hpp"
#include "beacon_landing/core/vector_clones.hpp"

namespace beacon_landing {

void BeaconLikelihood::prepare(const CameraModel& camera, const Eigen::Isometry3d& base_to_camera,
                               double roll, double pitch) {
  camera_ = &camera;
  roll_ = roll;
  pitch_ = pitch;
  basis_.roll = SinCos{std::sin(roll), std::cos(roll)};
  basis_.pitch = SinCos{std::sin(pitch), std::cos(pitch)};
  const Eigen::Matrix3d k_camera = camera.K() * base_to_camera.linear().transpose();
  const Eigen::Vector3d k_camera_offset = k_camera * base_to_camera.translation();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) basis_.k_camera[3 * r + c] = k_camera(r, c);
    basis_.k_camera_offset[r] = k_camera_offset(r);
  }
}

void BeaconLikelihood::setBeacons(const std::vector<Eigen::Vector2d>& beacons) {
  beacons_ = beacons;
  const size_t n = beacons.size();
  for (auto* v : {&beacon_u_, &beacon_v_}) v->resize(n);
  match_lights_.reserve(n);
  centre_.setZero();
  for (const Eigen::Vector2d& b : beacons) centre_ += b / static_cast<double>(n);
  for (size_t b = 0; b < n; ++b) {
    beacon_u_[b] = static_cast<float>(beacons[b].x() - centre_.x());
    beacon_v_[b] = static_cast<float>(beacons[b].y() - centre_.y());
  }
}

namespace {

BEACON_LANDING_VECTOR_CLONES
void scoreParticles(const scoring::ScoringInputs& in, ParticleSet* particles) {
  const NearestLightField& field = *in.field;
  const CameraModel::VisibilityGrid grid = in.camera->visibilityGrid();
  const float* lights = field.singleLights();
  const LikelihoodParameters& lp = *in.parameters;
  const scoring::SingleConstants k = scoring::singleConstants(field, lp);
  // The reverse term covers the strongest lights only (one bit each); the field is built from
  // the strongest first, so these are lights 0..63.
  const int claimable = std::min(field.lightCount(), 64);
  const int n = particles->size();
  // The beacons go in chunks through stack arrays: the compiler then knows that their stores
  // leave the field and the camera alone, and keeps those in registers across the lookups.
  constexpr int kChunk = 16;
  float depth[kChunk], u[kChunk], v[kChunk], d_sq[kChunk];
  for (int i = 0; i < n; ++i) {
    double h_double[9];
    scoring::particleHomography(*in.basis, particles->x[i], particles->y[i], particles->z[i],
                                particles->yaw[i], particles->roll_offset[i], particles->pitch_offset[i], h_double);
    scoring::centreHomography(in.centre_x, in.centre_y, h_double);
    float h[9];
    for (int e = 0; e < 9; ++e) h[e] = static_cast<float>(h_double[e]);
    float total = 0.0f;  // summed in beacon order, as a scalar loop would
    std::uint64_t claimed = 0;
    for (int first = 0; first < in.beacon_count; first += kChunk) {
      const int count = std::min(kChunk, in.beacon_count - first);
      const float* bu = in.beacon_u + first;
      const float* bv = in.beacon_v + first;
      // Three stages: the projections and the robust costs are branch-free loops the compiler
      // vectorises; only the lookups in between branch. A beacon behind the camera gets a
      // meaningless projection in stage 1 that stage 2 never reads.
      for (int b = 0; b < count; ++b) {
        const float w = h[6] * bu[b] + h[7] * bv[b] + h[8];
        const float inv_w = 1.0f / w;
        depth[b] = w;
        u[b] = (h[0] * bu[b] + h[1] * bv[b] + h[2]) * inv_w;
        v[b] = (h[3] * bu[b] + h[4] * bv[b] + h[5]) * inv_w;
      }
      for (int b = 0; b < count; ++b) {
        d_sq[b] = k.cap_sq;
        if (!(depth[b] >= k.min_depth) || !scoring::idealIsInImage(grid, u[b], v[b])) continue;
        int light;
        field.nearestSquared(u[b], v[b], &light);  // which light, exactly; its distance below
        d_sq[b] = scoring::squaredDistanceToLight(lights, k.cap_sq, u[b], v[b], &light);
        // Branch-free: whether a beacon claims its light is data-dependent and mispredicts.
        const bool claims = (d_sq[b] <= k.radius_sq) & (static_cast<unsigned>(light) < 64u);
        claimed |= std::uint64_t{claims} << (static_cast<unsigned>(light) & 63u);
      }
      if (k.q == 1.0f) {
        for (int b = 0; b < count; ++b) {
          const float d = std::sqrt(d_sq[b]);
          d_sq[b] = d / (d + k.p);  // now the cost
        }
      } else {
        for (int b = 0; b < count; ++b) d_sq[b] = scoring::robustCost(std::sqrt(d_sq[b]), k.p, k.q);
      }
      for (int b = 0; b < count; ++b) total += d_sq[b];
    }
    const int unexplained = claimable - scoring::bitCount(claimed);
    particles->log_weight[i] -= lp.gain * (static_cast<double>(total) + lp.unexplained_light_cost * unexplained);
  }
}

}  // namespace

bool BeaconLikelihood::kernelAvailable(Kernel kernel) {
  if (kernel != Kernel::kAvx2) return true;
#if BEACON_LANDING_HAS_AVX2_KERNEL
  return scoring::avx2Supported();
#else
  return false;
#endif
}

void BeaconLikelihood::accumulate(const NearestLightField& field, const LikelihoodParameters& lp,
                                  ParticleSet* particles, Kernel kernel) const {
  const scoring::ScoringInputs inputs{&basis_,          camera_,           &field,
                                      &lp,              centre_.x(),       centre_.y(),
                                      beacon_u_.data(), beacon_v_.data(), static_cast<int>(beacons_.size())};
#if BEACON_LANDING_HAS_AVX2_KERNEL
  if (kernel != Kernel::kScalar && kernelAvailable(Kernel::kAvx2)) {
    scoring::scoreParticlesAvx2(inputs, particles);
    return;
  }
#endif
  scoreParticles(inputs, particles);
}

void BeaconLikelihood::project(const Eigen::Vector3d& position, double yaw, const Eigen::Vector2d& attitude_offset,
                               std::vector<Eigen::Vector2d>* ideal, std::vector<bool>* visible,
                               std::vector<double>* depth) const {
  double h_rows[9];
  scoring::particleHomography(basis_, position.x(), position.y(), position.z(), yaw, attitude_offset.x(),
                              attitude_offset.y(), h_rows);
  const Eigen::Matrix3d h = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(h_rows);
  ideal->resize(beacons_.size());
  visible->resize(beacons_.size());
  if (depth != nullptr) depth->resize(beacons_.size());
  for (size_t b = 0; b < beacons_.size(); ++b) {
    const Eigen::Vector3d p = h * Eigen::Vector3d(beacons_[b].x(), beacons_[b].y(), 1.0);
    const bool in_front = p.z() >= scoring::kMinDepthM;
    if (depth != nullptr) (*depth)[b] = p.z();
    (*ideal)[b] = in_front ? Eigen::Vector2d(p.head<2>() / p.z()) : Eigen::Vector2d(-1e9, -1e9);
    (*visible)[b] = in_front && camera_->idealIsInImage((*ideal)[b].x(), (*ideal)[b].y());
  }
}

BeaconMatch BeaconLikelihood::match(const NearestLightField& field, const Eigen::Vector3d& position,
                                    double yaw, const Eigen::Vector2d& attitude_offset,
                                    double match_radius_px) const {
  std::vector<Eigen::Vector2d>& ideal = match_ideal_;
  std::vector<bool>& visible = match_visible_;
  project(position, yaw, attitude_offset, &ideal, &visible, &match_depth_);
  BeaconMatch m;
  double sum = 0.0;
  match_by_depth_.clear();
  match_lights_.clear();
  for (size_t b = 0; b < ideal.size(); ++b) {
    if (!visible[b]) continue;
    ++m.visible;
    int light = -1;
    const double d = field.nearest(ideal[b].x(), ideal[b].y(), &light);
    const bool matched = light >= 0 && d <= match_radius_px;
    if (matched) {
      ++m.matched;
      sum += d;
      match_lights_.push_back(light);
    }
    match_by_depth_.emplace_back(match_depth_[b], matched);
  }
  std::sort(match_lights_.begin(), match_lights_.end());
  m.matched_lights =
      static_cast<int>(std::unique(match_lights_.begin(), match_lights_.end()) - match_lights_.begin());
  m.mean_matched_distance_px = m.matched > 0 ? sum / m.matched : 0.0;
  m.nearest = std::min(m.visible, field.lightCount());
  std::nth_element(match_by_depth_.begin(), match_by_depth_.begin() + m.nearest, match_by_depth_.end());
  for (int k = 0; k < m.nearest; ++k) m.nearest_matched += match_by_depth_[static_cast<size_t>(k)].second;
  return m;
}

}  // namespace beacon_landing
