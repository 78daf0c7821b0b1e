#include "beacon_landing/core/motion_model.hpp"

#include <algorithm>
#include <cmath>
#include <Eigen/Cholesky>

#include "beacon_landing/core/fast_sincos.hpp"
#include "beacon_landing/core/geometry.hpp"
#include "beacon_landing/core/vector_clones.hpp"

namespace beacon_landing {

namespace {
// A fixed-wing on final never climbs or dives steeper than this; bounding the random walk keeps
// particles out of impossible corners of the state space.
constexpr double kMaxClimbRad = degToRad(30.0);

/*! The deviates of predict()'s random walks, movement and offsets for a block of particles,
 *  drawn in this order, field by field. */
struct MotionNoise {
  static constexpr int kBlock = 256;
  double yaw[kBlock], track[kBlock], climb[kBlock], speed[kBlock];
  double x[kBlock], y[kBlock], z[kBlock], roll[kBlock], pitch[kBlock];
  void draw(int count, FastRandom* rng) {
    for (double* field : {yaw, track, climb, speed, x, y, z, roll, pitch}) rng->gaussians(field, count);
  }
};
// roughen()'s deviates per particle (x, y, z, yaw, roll and pitch offsets) and its block.
constexpr int kRougheningDeviates = 6;
constexpr int kRougheningBlock = 256;

/*! What predict() computes once per frame for the movement and the offsets. */
struct MovementStep {
  double dt, position_sigma, offset_decay, offset_sigma, offset_bound;
};

/*! The movement along each particle's direction and the offsets' decay (vector_clones.hpp). */
BEACON_LANDING_VECTOR_CLONES
void moveParticles(const MovementStep& step, const MotionNoise& noise, int count, const double* __restrict speed,
                   const double* __restrict climb, const double* __restrict track, double* __restrict x,
                   double* __restrict y, double* __restrict z, double* __restrict roll_offset,
                   double* __restrict pitch_offset) {
  const double dt = step.dt, position_sigma = step.position_sigma;
  const double offset_decay = step.offset_decay, offset_sigma = step.offset_sigma, bound = step.offset_bound;
  for (int k = 0; k < count; ++k) {
    const SinCos climb_sc = fastSinCos(climb[k]), track_sc = fastSinCos(track[k]);
    const double horizontal = speed[k] * climb_sc.cos * dt;
    x[k] += horizontal * track_sc.cos + position_sigma * noise.x[k];
    y[k] += horizontal * track_sc.sin + position_sigma * noise.y[k];
    z[k] += speed[k] * climb_sc.sin * dt + position_sigma * noise.z[k];
    roll_offset[k] = clampAttitudeOffset(offset_decay * roll_offset[k] + offset_sigma * noise.roll[k], bound);
    pitch_offset[k] = clampAttitudeOffset(offset_decay * pitch_offset[k] + offset_sigma * noise.pitch[k], bound);
  }
}
}  // namespace

void MotionModel::predict(double dt, double yaw_change, double noise_scale, ParticleSet* p,
                          FastRandom* rng) const {
  if (!(dt > 0.0)) return;
  const double sqrt_dt = std::sqrt(dt) * noise_scale;
  const double yaw_sigma = degToRad(config_.yaw_noise_deg) * sqrt_dt;
  const double track_sigma = degToRad(config_.track_noise_deg) * sqrt_dt;
  const double climb_sigma = degToRad(config_.climb_noise_deg) * sqrt_dt;
  const double speed_sigma = config_.speed_noise_mps * sqrt_dt;
  const double position_sigma = config_.position_noise_m * sqrt_dt;
  // The attitude offsets are Ornstein-Uhlenbeck processes: an IMU's roll/pitch error wanders
  // slowly but stays bounded, and without lights to tell it, the cloud's offsets drift back to
  // the prior instead of taking up whatever the clutter suggests.
  const double offset_decay = std::exp(-dt / config_.attitude_offset_time_constant_s);
  const double offset_sigma =
      degToRad(config_.attitude_sigma_deg) * std::sqrt(1.0 - offset_decay * offset_decay) * noise_scale;
  const double offset_bound = degToRad(config_.max_attitude_offset_deg);
  const int n = p->size();
  // Blocks of particles in two passes: the draws, in the generator's order per particle, and the
  // angles' random walks (wrapAngle branches) in a scalar pass; the movement and the offsets,
  // sines and cosines included, in a branch-free pass the compiler vectorises.
  MotionNoise noise;
  for (int first = 0; first < n; first += MotionNoise::kBlock) {
    const int count = std::min(MotionNoise::kBlock, n - first);
    noise.draw(count, rng);
    for (int k = 0; k < count; ++k) {
      const int i = first + k;
      p->yaw[i] = wrapAngle(p->yaw[i] + yaw_change + yaw_sigma * noise.yaw[k]);
      p->track[i] = wrapAngle(p->track[i] + yaw_change + track_sigma * noise.track[k]);
      p->climb[i] = std::clamp(p->climb[i] + climb_sigma * noise.climb[k], -kMaxClimbRad, kMaxClimbRad);
      p->speed[i] = std::max(0.0, p->speed[i] + speed_sigma * noise.speed[k]);
    }
    const MovementStep step{dt, position_sigma, offset_decay, offset_sigma, offset_bound};
    moveParticles(step, noise, count, p->speed.data() + first, p->climb.data() + first, p->track.data() + first,
                  p->x.data() + first, p->y.data() + first, p->z.data() + first, p->roll_offset.data() + first,
                  p->pitch_offset.data() + first);
  }
}

void MotionModel::roughen(const CloudMoments& m, ParticleSet* p, FastRandom* rng) const {
  const double k = config_.roughening;
  if (!(k > 0.0)) return;
  // N^(-1/d) with d = 9 state dimensions.
  const double scale = k * std::pow(static_cast<double>(p->size()), -1.0 / 9.0);
  const double sx = scale * std::sqrt(m.pose_covariance(0, 0));
  const double sy = scale * std::sqrt(m.pose_covariance(1, 1));
  const double sz = scale * std::sqrt(m.pose_covariance(2, 2));
  const double syaw = scale * std::sqrt(m.pose_covariance(3, 3));
  const double sroll = scale * std::sqrt(m.attitude_offset_covariance(0, 0));
  const double spitch = scale * std::sqrt(m.attitude_offset_covariance(1, 1));
  const double offset_bound = degToRad(config_.max_attitude_offset_deg);
  const int n = p->size();
  double drawn[kRougheningDeviates * kRougheningBlock];
  for (int first = 0; first < n; first += kRougheningBlock) {
    const int count = std::min(kRougheningBlock, n - first);
    rng->gaussians(drawn, kRougheningDeviates * count);
    for (int k = 0; k < count; ++k) {
      const int i = first + k;
      const double* d = drawn + kRougheningDeviates * k;
      p->x[i] += sx * d[0];
      p->y[i] += sy * d[1];
      p->z[i] += sz * d[2];
      p->yaw[i] = wrapAngle(p->yaw[i] + syaw * d[3]);
      p->roll_offset[i] = clampAttitudeOffset(p->roll_offset[i] + sroll * d[4], offset_bound);
      p->pitch_offset[i] = clampAttitudeOffset(p->pitch_offset[i] + spitch * d[5], offset_bound);
    }
  }
}

void MotionModel::injectAlongRunway(ParticleSet* p, FastRandom* rng) const {
  const int n = p->size();
  const int count = static_cast<int>(config_.injection_ratio * n + rng->uniform());
  const double span = config_.injection_span_m;
  for (int k = 0; k < count; ++k) {
    const int i = std::min(n - 1, static_cast<int>(rng->uniform() * n));
    p->x[i] += span * (2.0 * rng->uniform() - 1.0);
  }
}

void MotionModel::injectAroundPose(const Eigen::Matrix<double, 6, 1>& pose,
                                   const Eigen::Matrix<double, 6, 6>& covariance, double roll, double pitch,
                                   ParticleSet* p, FastRandom* rng) const {
  const int n = p->size();
  const int count = static_cast<int>(config_.refinement_injection_ratio * n + rng->uniform());
  if (count == 0) return;
  const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(covariance);
  if (llt.info() != Eigen::Success) return;
  const Eigen::Matrix<double, 6, 6> l = llt.matrixL();
  const double offset_bound = degToRad(config_.max_attitude_offset_deg);
  for (int k = 0; k < count; ++k) {
    const int i = std::min(n - 1, static_cast<int>(rng->uniform() * n));
    Eigen::Matrix<double, 6, 1> standard;
    for (int d = 0; d < 6; ++d) standard(d) = rng->gaussian();
    const Eigen::Matrix<double, 6, 1> draw = pose + l * standard;
    p->x[i] = draw(0);
    p->y[i] = draw(1);
    p->z[i] = draw(2);
    p->yaw[i] = wrapAngle(draw(3));
    p->pitch_offset[i] = clampAttitudeOffset(wrapAngle(draw(4) - pitch), offset_bound);
    p->roll_offset[i] = clampAttitudeOffset(wrapAngle(draw(5) - roll), offset_bound);
  }
}

}  // namespace beacon_landing
