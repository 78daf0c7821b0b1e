#pragma once
/*! \file particle_set.hpp
 *  The particles of the paper's state (position, azimuth, movement azimuth and pitch, speed) plus
 *  the error of the IMU's roll and pitch, in structure-of-arrays form, so that the per-frame loops
 *  stream through memory and vectorise.
 *
 *  Why the attitude error is a state: a constant IMU pitch error of 0.3 deg moves every beacon
 *  by 5 px, while 25 m along the runway at 700 m moves them by 1-2 px. Taken as exact, the IMU's
 *  attitude drags the cloud tens of metres along the runway, and from there into the alias one
 *  beacon spacing on. The lights themselves tell pitch (a common shift) from distance (a change
 *  of the pattern's scale), so each particle carries its own offsets and the likelihood sorts
 *  them out.
 *  Weights live in log space until normalise(), which subtracts the maximum (amcl's lesson).
 */

#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include "beacon_landing/core/fast_random.hpp"
#include "beacon_landing/core/geometry.hpp"

namespace beacon_landing {

/*! The widest bound of the attitude offsets (filter/max_attitude_offset_deg may only narrow
 *  it): an attitude solution off by more than this is broken, not biased; the bound also keeps
 *  the likelihood's small-angle series exact to 1e-7. */
constexpr double kMaxAttitudeOffsetRad = degToRad(5.0);
inline double clampAttitudeOffset(double offset, double bound_rad = kMaxAttitudeOffsetRad) {
  return std::clamp(offset, -bound_rad, bound_rad);
}

/*! Weighted mean and covariance of the cloud; yaw and track use circular statistics. */
struct CloudMoments {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // runway frame
  /*! Covariance of (x, y, z, yaw). */
  Eigen::Matrix4d pose_covariance = Eigen::Matrix4d::Identity();
  /*! Mean and covariance of the IMU attitude error (roll offset, pitch offset), rad. */
  Eigen::Vector2d attitude_offset = Eigen::Vector2d::Zero();
  Eigen::Matrix2d attitude_offset_covariance = Eigen::Matrix2d::Identity();
  Eigen::Matrix3d velocity_covariance = Eigen::Matrix3d::Identity();
  /*! Weight of the particles the moments were taken over (1 for the whole cloud). */
  double mode_mass = 1.0;
};

class ParticleSet {
 public:
  /*! Allocates every buffer once; nothing below allocates for the same count. */
  void resize(int count);
  int size() const { return static_cast<int>(x.size()); }

  /*! Multiplies the weights by exp(temperature * log_weight) and normalises them; uniform if every
   *  weight vanishes or is NaN. log_weight is reset to zero. Returns Kish's effective sample size. */
  double normalize(double temperature = 1.0);
  /*! The largest temperature in (0, 1] whose update keeps the effective sample size at or above
   *  \p min_ess (bisection). Tempering lets evidence accumulate over frames instead of collapsing
   *  the cloud onto whichever mode happened to hold the most particles in the first frame. */
  double temperatureForEss(double min_ess) const;
  /*! Systematic (low-variance) resampling; weights become uniform. */
  void resampleSystematic(FastRandom* rng);
  /*! Moments under the current normalised weights. With \p mode_radius_m > 0, only over the
   *  particles horizontally within that radius of the heaviest one: the mean of a cloud split
   *  between a beacon row and its alias one spacing away lies in neither. */
  CloudMoments moments(double mode_radius_m = 0.0) const;
  /*! Index of the largest weight. */
  int bestIndex() const;

  // State, one entry per particle.
  std::vector<double> x, y, z;   // position of the base frame in the runway frame, m
  std::vector<double> yaw;       // azimuth of the base x axis, rad, CCW from the runway x axis
  std::vector<double> track;     // azimuth of the movement direction, rad
  std::vector<double> climb;     // pitch of the movement direction (flight-path angle), rad, up positive
  std::vector<double> speed;     // ground speed, m/s
  std::vector<double> roll_offset, pitch_offset;  // added to the IMU's roll and pitch, rad
  std::vector<double> log_weight;  // accumulated by the likelihoods, reset by normalize()
  std::vector<double> weight;      // normalised, valid after normalize()

 private:
  /*! Normalised weights of the update at \p temperature, into \p out; returns their ESS. */
  double essAt(double temperature, std::vector<double>* out) const;

  static constexpr int kStateFields = 9;
  mutable std::vector<double> candidate_weight_;
  mutable std::vector<double> velocity_x_, velocity_y_, velocity_z_, yaw_sin_, yaw_cos_;  // scratch of moments()
  std::vector<double> scratch_[kStateFields];
  std::vector<int> picks_;          // resampleSystematic(): the source of each particle
  std::vector<int> covered_count_;  // resampleSystematic(): sources by the targets they cover
};

}  // namespace beacon_landing
