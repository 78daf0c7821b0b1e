#pragma once
/*! \file alias_monitor.hpp
 *  The aliases of a regular beacon layout, watched for the whole approach. Two rows of evenly
 *  spaced beacons seen from one spacing further back at the same height give the same image but
 *  at the rows' ends, so only the end beacons tell the pose from its alias; a particle cloud
 *  settled on one of them holds no particle at the other and never sees the difference. With
 *  the end beacons dead the two are the same image: no estimator can tell them apart, and the
 *  honest answer is a covariance that covers both.
 *
 *  The monitor finds the layout's self-overlapping shifts once. Each shift of the estimate
 *  predicts beacons at a set of ground points; together they are a short list (the layout and a
 *  few spacings beyond its ends). On every tracked frame each ground point in view, and resolved
 *  from the points in front of it, is looked at: a light within the match radius or none. Over
 *  the frames a point becomes lit (a light in most looks) or dark. A pose is then as likely as
 *  its points say: each of its beacons found dark is a dead beacon, each lit point it has no
 *  beacon for a false light; the log-likelihood ratios weigh the aliases against the estimate.
 *  How often beacons fail is not known in advance (one in a hundred on a kept strip, a third on
 *  a neglected one): its rate is integrated out under a Beta prior, so the dark beacons the
 *  estimate itself needs tell how much a few more of them cost an alias.
 *  While the aliases together keep more weight than the integrity risk, the heaviest of them
 *  widen the published covariance by their whole shifts, and integrity is withheld.
 *
 *  Why points and not frames: the scene is static, so a dead beacon or a hot spot looks the same
 *  in every frame. Summed frame by frame, one dead beacon would be worth hundreds of nats and
 *  would rule out the truth itself; as a point it counts once. The monitor does not move the
 *  estimate: with dead beacons the likelier pose is not always the true one (README "Layout
 *  aliases"). A layout without self-overlap has no aliases and costs nothing. ROS-free.
 */

#include <Eigen/Geometry>
#include <vector>

#include "beacon_landing/core/beacon_likelihood.hpp"
#include "beacon_landing/core/camera_model.hpp"
#include "beacon_landing/core/estimator_config.hpp"
#include "beacon_landing/core/nearest_light_field.hpp"

namespace beacon_landing {

/*! Shifts d of the ground plane under which at least \p min_overlap_fraction of the beacons land
 *  within \p tolerance_m of a beacon, the \p max_aliases most overlapping first (ties: shortest
 *  first). Each shift is the mean of its coinciding pairs' offsets; d and -d both appear. */
std::vector<Eigen::Vector2d> findLayoutAliases(const std::vector<Eigen::Vector2d>& beacons, double tolerance_m,
                                               double min_overlap_fraction, int max_aliases);

/*! What the ground points say about the estimate against its aliases. */
struct AliasAssessment {
  /*! Posterior mass of all aliases together, equal priors: near 0 when the points rule them
   *  out, K/(K+1) before any point has been looked at. */
  double probability = 0.0;
  /*! Whether the aliases together keep more than the integrity risk. */
  bool not_ruled_out = false;
  /*! sum of d d^T over the aliases not ruled out (the heaviest, until the weight of the others
   *  is at most the integrity risk), runway x-y, m^2: the position is known only up to their
   *  shifts, and 3 sigma must reach the farthest (a mixture's moment would not: an alias of
   *  weight 0.01 adds 10 m of sigma at 100 m). */
  Eigen::Matrix2d spread = Eigen::Matrix2d::Zero();
};

class AliasMonitor {
 public:
  /*! Finds the aliases of \p beacons and their ground points; \p config must have passed
   *  EstimatorConfig::validate(). */
  void configure(const AliasConfig& config, const std::vector<Eigen::Vector2d>& beacons);
  const std::vector<Eigen::Vector2d>& aliases() const { return aliases_; }

  /*! Forgets what the ground points looked like (a new lock). */
  void reset();

  /*! One tracked frame: looks at the ground points from the estimate (\p position, \p yaw; the
   *  IMU's \p roll and \p pitch plus \p attitude_offset, as for a particle) through \p camera
   *  mounted at \p base_to_camera, against the frame's lights in \p field, and weighs the
   *  aliases. \p match_radius_px: a light this close to a point is its light. The heaviest
   *  aliases are covered until those left out weigh at most \p integrity_risk together
   *  (1 - integrity/confidence). No allocation. */
  AliasAssessment update(const Eigen::Vector3d& position, double yaw, double roll, double pitch,
                         const Eigen::Vector2d& attitude_offset, const CameraModel& camera,
                         const Eigen::Isometry3d& base_to_camera, const NearestLightField& field,
                         double match_radius_px, double integrity_risk);

  /*! Log-likelihood ratio of each alias against the estimate, in aliases() order, as of the
   *  last update(). */
  const std::vector<double>& evidence() const { return evidence_; }

 private:
  /*! Negative log-likelihood of hypothesis \p h (0: the estimate, k + 1: alias k). */
  double cost(size_t h) const;

  AliasConfig config_;
  double dead_prior_ = 0.0, lit_prior_ = 0.0;  // the dead-beacon rate's Beta prior, in points
  double log_false_light_ = 0.0, log_no_false_light_ = 0.0;
  std::vector<Eigen::Vector2d> aliases_;
  std::vector<Eigen::Vector2d> ground_points_;
  std::vector<std::vector<bool>> has_beacon_;  // [hypothesis][ground point]
  std::vector<int> looks_, lit_looks_;         // per ground point, since the last reset
  std::vector<double> evidence_;
  std::vector<double> weight_;  // posterior weight per alias, scratch of update()
  BeaconLikelihood projection_;  // projects the ground points
  std::vector<Eigen::Vector2d> projected_;
  std::vector<bool> in_view_;
  std::vector<double> depth_;
};

}  // namespace beacon_landing
