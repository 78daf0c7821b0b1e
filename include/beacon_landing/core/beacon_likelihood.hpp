#pragma once
/*! \file beacon_likelihood.hpp
 *  The paper's measurement model (eq. 1 and 3). Each particle's ground-plane homography
 *  H = K [r1 r2 t] (camera extrinsics included) projects the known beacons into ideal pixels;
 *  the nearest-light distance D under each projection is scored with the saturating robust cost
 *  D / (D + P)^q, and log w = -gain * sum(cost). Beacons behind the camera or outside the image
 *  cost as much as a beacon with no light near it, so a particle cannot gain weight by looking
 *  away from the runway. Lights that no beacon explains cost too (a one-bit-per-light reverse
 *  term). No beacon labelling is needed.
 */

#include <Eigen/Geometry>
#include <vector>

#include "beacon_landing/core/camera_model.hpp"
#include "beacon_landing/core/fast_sincos.hpp"
#include "beacon_landing/core/nearest_light_field.hpp"
#include "beacon_landing/core/particle_set.hpp"

namespace beacon_landing {

/*! Shape of the robust cost for one frame (P widens while acquiring). */
struct LikelihoodParameters {
  double p_px = 1.0;
  double q = 1.0;
  double gain = 1.0;
  double match_radius_px = 3.0;
  /*! Cost of a strong light that no beacon of the particle explains. Without it a particle one
   *  beacon spacing further along a regular row, whose nearest pair is out of view, fits as well
   *  as the truth: only the far pair it leaves unexplained tells them apart. */
  double unexplained_light_cost = 0.5;
};

/*! How well one pose explains the frame, for the lifecycle and the status message. */
struct BeaconMatch {
  int visible = 0;
  int matched = 0;
  /*! The distinct lights the matched beacons fall on. Far beacons lie within pixels of each
   *  other, so a wrong pose far behind can match several of them to one light: on the rollout
   *  past a short layout's end, two lights held a pose 600 m behind as matching six beacons. */
  int matched_lights = 0;
  double mean_matched_distance_px = 0.0;
  /*! The visible beacons nearest the camera, as many as there are lights (or all visible ones),
   *  and how many of them matched. Far out a wide-angle lens has every beacon in view while
   *  only the nearest few are bright enough to detect: the share of all visible beacons
   *  matched is then low for the true pose too, while a wrong pose that explains a few lights
   *  with far beacons leaves the near ones unmatched. */
  int nearest = 0;
  int nearest_matched = 0;
};

class BeaconLikelihood {
 public:
  void setBeacons(const std::vector<Eigen::Vector2d>& beacons);

  /*! Per frame: the parts of the projection that all particles share, at the IMU's roll and
   *  pitch; each particle adds its own attitude offsets to them. */
  void prepare(const CameraModel& camera, const Eigen::Isometry3d& base_to_camera, double roll,
               double pitch);
  double roll() const { return roll_; }
  /*! The mean of the beacons set, runway x-y. */
  const Eigen::Vector2d& centre() const { return centre_; }
  double pitch() const { return pitch_; }

  /*! The implementations of accumulate(), which give the same bits: kAuto is the fastest the
   *  CPU runs, kScalar the portable loop (vector_clones.hpp), kAvx2 eight particles at a time
   *  (particle_scoring.hpp). */
  enum class Kernel { kAuto, kScalar, kAvx2 };
  /*! Whether this build and CPU run \p kernel; accumulate() takes kScalar for one that they do not. */
  static bool kernelAvailable(Kernel kernel);

  /*! Adds the beacon log-likelihood of every particle to its log weight. */
  void accumulate(const NearestLightField& field, const LikelihoodParameters& parameters,
                  ParticleSet* particles, Kernel kernel = Kernel::kAuto) const;

  /*! Scores one pose (the estimate): visible beacons, and those within \p match_radius_px.
   *  \p attitude_offset (roll, pitch) is added to the prepared attitude, as for a particle. */
  BeaconMatch match(const NearestLightField& field, const Eigen::Vector3d& position, double yaw,
                    const Eigen::Vector2d& attitude_offset, double match_radius_px) const;

  /*! Ideal-pixel projections of the beacons seen from a pose; false entries in \p visible are
   *  behind the camera or outside the image. \p depth, if given, gets each beacon's depth along
   *  the optical axis, m. */
  void project(const Eigen::Vector3d& position, double yaw, const Eigen::Vector2d& attitude_offset,
               std::vector<Eigen::Vector2d>* ideal, std::vector<bool>* visible,
               std::vector<double>* depth = nullptr) const;

  /*! What every particle's homography shares in a frame, in plain arrays: the kernels of
   *  accumulate() (particle_scoring.hpp) read it. */
  struct ProjectionBasis {
    double k_camera[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};  // K * R_bc^T, row-major
    double k_camera_offset[3] = {0, 0, 0};             // K * R_bc^T * t_bc
    // The body's rotation is Ry(pitch) * E * Rx(roll), E = Ry(pitch offset) * Rx(roll offset),
    // which is Ry(pitch + pitch offset) * Rx(roll + roll offset): the offsets add to the angles.
    SinCos roll{0.0, 1.0}, pitch{0.0, 1.0};
  };

 private:
  std::vector<Eigen::Vector2d> beacons_;
  // The beacons again for the kernels (particle_scoring.hpp): less their centre, one array per
  // coordinate, in single precision.
  Eigen::Vector2d centre_ = Eigen::Vector2d::Zero();
  std::vector<float> beacon_u_, beacon_v_;
  const CameraModel* camera_ = nullptr;
  double roll_ = 0.0, pitch_ = 0.0;
  ProjectionBasis basis_;
  // Reused by match() so that scoring the estimate does not allocate per frame.
  mutable std::vector<Eigen::Vector2d> match_ideal_;
  mutable std::vector<bool> match_visible_;
  mutable std::vector<double> match_depth_;
  mutable std::vector<std::pair<double, bool>> match_by_depth_;  // (depth, matched) of the visible beacons
  mutable std::vector<int> match_lights_;  // the light of each matched beacon
};

}  // namespace beacon_landing
