#include "beacon_landing/core/particle_set.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "beacon_landing/core/fast_sincos.hpp"
#include "beacon_landing/core/geometry.hpp"

namespace beacon_landing {

void ParticleSet::resize(int count) {
  for (auto* v : {&x, &y, &z, &yaw, &track, &climb, &speed, &roll_offset, &pitch_offset, &log_weight})
    v->assign(count, 0.0);
  weight.assign(count, count > 0 ? 1.0 / count : 0.0);
  for (auto& s : scratch_) s.assign(count, 0.0);
  candidate_weight_.assign(count, 0.0);
  for (auto* v : {&velocity_x_, &velocity_y_, &velocity_z_}) v->assign(count, 0.0);
  picks_.assign(count, 0);
}

double ParticleSet::essAt(double temperature, std::vector<double>* out) const {
  const int n = size();
  double max_log = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    const double l = temperature * log_weight[i] + std::log(weight[i]);
    (*out)[i] = l;
    if (l > max_log) max_log = l;  // NaN never compares greater
  }
  double sum = 0.0;
  if (std::isfinite(max_log)) {
    for (int i = 0; i < n; ++i) {
      const double w = std::exp((*out)[i] - max_log);
      (*out)[i] = std::isfinite(w) ? w : 0.0;
      sum += (*out)[i];
    }
  }
  if (!(sum > 0.0)) {
    std::fill(out->begin(), out->end(), 1.0 / n);
    return n;
  }
  const double inv = 1.0 / sum;
  double sum_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    (*out)[i] *= inv;
    sum_sq += (*out)[i] * (*out)[i];
  }
  return 1.0 / sum_sq;
}

double ParticleSet::normalize(double temperature) {
  const double ess = essAt(temperature, &candidate_weight_);
  weight.swap(candidate_weight_);
  std::fill(log_weight.begin(), log_weight.end(), 0.0);
  return ess;
}

double ParticleSet::temperatureForEss(double min_ess) const {
  if (essAt(1.0, &candidate_weight_) >= min_ess) return 1.0;
  double lo = 0.0, hi = 1.0;
  for (int iter = 0; iter < 12; ++iter) {
    const double mid = 0.5 * (lo + hi);
    (essAt(mid, &candidate_weight_) >= min_ess ? lo : hi) = mid;
  }
  return std::max(lo, 1e-4);
}

void ParticleSet::resampleSystematic(FastRandom* rng) {
  const int n = size();
  const double step = 1.0 / n;
  double target = rng->uniform() * step;
  double cumulative = weight[0];
  int source = 0;
  for (int i = 0; i < n; ++i) {
    while (target > cumulative && source < n - 1) cumulative += weight[++source];
    picks_[i] = source;
    target += step;
  }
  std::vector<double>* state[kStateFields] = {&x, &y, &z, &yaw, &track, &climb, &speed, &roll_offset, &pitch_offset};
  for (int f = 0; f < kStateFields; ++f) {
    const std::vector<double>& from = *state[f];
    std::vector<double>& to = scratch_[f];
    for (int i = 0; i < n; ++i) to[i] = from[picks_[i]];
    state[f]->swap(to);
  }
  std::fill(weight.begin(), weight.end(), step);
}

int ParticleSet::bestIndex() const {
  return static_cast<int>(std::max_element(weight.begin(), weight.end()) - weight.begin());
}


CloudMoments ParticleSet::moments(double mode_radius_m) const {
  CloudMoments m;
  const int n = size();
  if (n == 0) return m;
  // w: the weights the moments are taken under, renormalised over the mode.
  std::vector<double>& w = candidate_weight_;
  w.assign(weight.begin(), weight.end());
  if (mode_radius_m > 0.0) {
    const int best = bestIndex();
    const double r2 = mode_radius_m * mode_radius_m;
    double mass = 0.0;
    for (int i = 0; i < n; ++i) {
      const double dx = x[i] - x[best], dy = y[i] - y[best];
      if (dx * dx + dy * dy > r2) w[i] = 0.0;
      mass += w[i];
    }
    m.mode_mass = mass;
    if (mass > 0.0) {
      for (double& v : w) v /= mass;
    }
  }
  // One pass for the trigonometry: the velocity of each particle, and the yaw on the circle.
  double sin_sum = 0.0, cos_sum = 0.0;
  for (int i = 0; i < n; ++i) {
    if (w[i] == 0.0) continue;
    const SinCos c = fastSinCos(climb[i]), t = fastSinCos(track[i]), a = fastSinCos(yaw[i]);
    const double s = speed[i];
    velocity_x_[i] = s * c.cos * t.cos;
    velocity_y_[i] = s * c.cos * t.sin;
    velocity_z_[i] = s * c.sin;
    sin_sum += w[i] * a.sin;
    cos_sum += w[i] * a.cos;
    m.position += w[i] * Eigen::Vector3d(x[i], y[i], z[i]);
    m.attitude_offset += w[i] * Eigen::Vector2d(roll_offset[i], pitch_offset[i]);
    m.velocity += w[i] * Eigen::Vector3d(velocity_x_[i], velocity_y_[i], velocity_z_[i]);
  }
  m.yaw = std::atan2(sin_sum, cos_sum);
  Eigen::Matrix4d pose_cov = Eigen::Matrix4d::Zero();
  Eigen::Matrix3d vel_cov = Eigen::Matrix3d::Zero();
  Eigen::Matrix2d offset_cov = Eigen::Matrix2d::Zero();
  for (int i = 0; i < n; ++i) {
    if (w[i] == 0.0) continue;
    // Yaw deviations are taken on the circle so a cloud straddling +-pi is not torn apart.
    // remainder() is exact, so the common in-range case may skip it without changing a bit.
    const double yaw_offset = yaw[i] - m.yaw;
    const Eigen::Vector4d d(x[i] - m.position.x(), y[i] - m.position.y(), z[i] - m.position.z(),
                            std::abs(yaw_offset) < kPi ? yaw_offset : std::remainder(yaw_offset, 2.0 * kPi));
    pose_cov.noalias() += w[i] * d * d.transpose();
    const Eigen::Vector3d dv = Eigen::Vector3d(velocity_x_[i], velocity_y_[i], velocity_z_[i]) - m.velocity;
    vel_cov.noalias() += w[i] * dv * dv.transpose();
    const Eigen::Vector2d da = Eigen::Vector2d(roll_offset[i], pitch_offset[i]) - m.attitude_offset;
    offset_cov.noalias() += w[i] * da * da.transpose();
  }
  m.pose_covariance = pose_cov;
  m.velocity_covariance = vel_cov;
  m.attitude_offset_covariance = offset_cov;
  return m;
}

}  // namespace beacon_landing
