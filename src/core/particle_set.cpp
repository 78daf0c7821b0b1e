#include "beacon_landing/core/particle_set.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "beacon_landing/core/fast_exp.hpp"
#include "beacon_landing/core/fast_sincos.hpp"
#include "beacon_landing/core/geometry.hpp"
#include "beacon_landing/core/vector_clones.hpp"

namespace beacon_landing {

namespace {
/*! The velocity of every particle, and its yaw on the unit circle: a branch-free pass over the
 *  arrays, which the compiler vectorises (vector_clones.hpp; fastSinCos is lane-wise), so that
 *  the weighted sums after it, which must stay in particle order, are left with no
 *  trigonometry. */
BEACON_LANDING_VECTOR_CLONES
void velocitiesAndHeadings(int n, const double* __restrict speed, const double* __restrict climb,
                           const double* __restrict track, const double* __restrict yaw, double* __restrict vx,
                           double* __restrict vy, double* __restrict vz, double* __restrict yaw_sin,
                           double* __restrict yaw_cos) {
  for (int i = 0; i < n; ++i) {
    const SinCos c = fastSinCos(climb[i]), t = fastSinCos(track[i]), a = fastSinCos(yaw[i]);
    const double s = speed[i];
    vx[i] = s * c.cos * t.cos;
    vy[i] = s * c.cos * t.sin;
    vz[i] = s * c.sin;
    yaw_sin[i] = a.sin;
    yaw_cos[i] = a.cos;
  }
}

/*! sum += (weight d) d^T. */
template <int N>
inline void addOuter(double weight, const double (&d)[N], double (&sum)[N][N]) {
  double wd[N];
  for (int r = 0; r < N; ++r) wd[r] = weight * d[r];
  for (int r = 0; r < N; ++r)
    for (int c = 0; c < N; ++c) sum[r][c] += wd[r] * d[c];
}

/*! values[i] = e^(values[i] - shift) for values at most \p shift, 0 for NaN (vectorised). */
BEACON_LANDING_VECTOR_CLONES
void exponentials(int n, double shift, double* __restrict values) {
  for (int i = 0; i < n; ++i) values[i] = fastExpNonPositive(values[i] - shift);
}

}  // namespace

void ParticleSet::resize(int count) {
  for (auto* v : {&x, &y, &z, &yaw, &track, &climb, &speed, &roll_offset, &pitch_offset, &log_weight})
    v->assign(count, 0.0);
  weight.assign(count, count > 0 ? 1.0 / count : 0.0);
  for (auto& s : scratch_) s.assign(count, 0.0);
  candidate_weight_.assign(count, 0.0);
  for (auto* v : {&velocity_x_, &velocity_y_, &velocity_z_, &yaw_sin_, &yaw_cos_}) v->assign(count, 0.0);
  picks_.assign(count, 0);
  covered_count_.assign(count + 1, 0);
}

double ParticleSet::essAt(double temperature, std::vector<double>* out) const {
  const int n = size();
  double max_log = -std::numeric_limits<double>::infinity();
  // After a resampling every weight is the same: its logarithm is taken once.
  double last_weight = std::numeric_limits<double>::quiet_NaN(), log_last_weight = 0.0;
  for (int i = 0; i < n; ++i) {
    if (!(weight[i] == last_weight)) {
      last_weight = weight[i];
      log_last_weight = std::log(last_weight);
    }
    const double l = temperature * log_weight[i] + log_last_weight;
    (*out)[i] = l;
    if (l > max_log) max_log = l;  // NaN never compares greater
  }
  double sum = 0.0;
  if (std::isfinite(max_log)) {
    exponentials(n, max_log, out->data());
    for (int i = 0; i < n; ++i) sum += (*out)[i];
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
  // Target i, at (offset + i) / n, takes the first source whose cumulative weight reaches it.
  // Without a branch per target (the classic two-pointer walk mispredicts about once per
  // particle): source j covers the first covered_j = floor(n C_j - offset) + 1 targets, so
  // target i takes the number of sources before the last whose covered_j <= i, a running sum
  // of a histogram of the covered_j. NaN lands in the last bin and picks no earlier source.
  const double offset = rng->uniform();
  std::fill(covered_count_.begin(), covered_count_.end(), 0);
  double cumulative = 0.0;
  for (int j = 0; j + 1 < n; ++j) {
    cumulative += weight[j];
    const double covered = std::min(static_cast<double>(n), cumulative * n - offset + 1.0);
    ++covered_count_[covered > 0.0 ? static_cast<size_t>(covered) : 0];
  }
  int source = 0;
  for (int i = 0; i < n; ++i) {
    source += covered_count_[i];
    picks_[i] = source;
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
  velocitiesAndHeadings(n, speed.data(), climb.data(), track.data(), yaw.data(), velocity_x_.data(),
                        velocity_y_.data(), velocity_z_.data(), yaw_sin_.data(), yaw_cos_.data());
  // Sums in scalars, not Eigen temporaries (each cost a store-forwarding stall).
  double sin_sum = 0.0, cos_sum = 0.0;
  double position[3] = {}, offset[2] = {}, velocity[3] = {};
  for (int i = 0; i < n; ++i) {
    if (w[i] == 0.0) continue;
    sin_sum += w[i] * yaw_sin_[i];
    cos_sum += w[i] * yaw_cos_[i];
    position[0] += w[i] * x[i];
    position[1] += w[i] * y[i];
    position[2] += w[i] * z[i];
    offset[0] += w[i] * roll_offset[i];
    offset[1] += w[i] * pitch_offset[i];
    velocity[0] += w[i] * velocity_x_[i];
    velocity[1] += w[i] * velocity_y_[i];
    velocity[2] += w[i] * velocity_z_[i];
  }
  m.position = Eigen::Vector3d(position[0], position[1], position[2]);
  m.attitude_offset = Eigen::Vector2d(offset[0], offset[1]);
  m.velocity = Eigen::Vector3d(velocity[0], velocity[1], velocity[2]);
  m.yaw = std::atan2(sin_sum, cos_sum);
  // Second pass, the covariances: element (r, c) sums (w d_r) d_c, as Eigen's outer product
  // does, in scalars for the same reason.
  double pose_cov[4][4] = {}, vel_cov[3][3] = {}, offset_cov[2][2] = {};
  for (int i = 0; i < n; ++i) {
    if (w[i] == 0.0) continue;
    // Yaw deviations are taken on the circle so a cloud straddling +-pi is not torn apart.
    // remainder() is exact, so the common in-range case may skip it without changing a bit.
    const double yaw_offset = yaw[i] - m.yaw;
    const double d[4] = {x[i] - m.position.x(), y[i] - m.position.y(), z[i] - m.position.z(),
                         std::abs(yaw_offset) < kPi ? yaw_offset : std::remainder(yaw_offset, 2.0 * kPi)};
    const double dv[3] = {velocity_x_[i] - m.velocity.x(), velocity_y_[i] - m.velocity.y(),
                          velocity_z_[i] - m.velocity.z()};
    const double da[2] = {roll_offset[i] - m.attitude_offset.x(), pitch_offset[i] - m.attitude_offset.y()};
    addOuter(w[i], d, pose_cov);
    addOuter(w[i], dv, vel_cov);
    addOuter(w[i], da, offset_cov);
  }
  m.pose_covariance = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(&pose_cov[0][0]);
  m.velocity_covariance = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(&vel_cov[0][0]);
  m.attitude_offset_covariance = Eigen::Map<const Eigen::Matrix<double, 2, 2, Eigen::RowMajor>>(&offset_cov[0][0]);
  return m;
}

}  // namespace beacon_landing
