#pragma once
/*! \file trajectory.hpp
 *  Estimates against ground truth: the truth trajectory interpolated at each estimate's stamp and
 *  the per-frame errors the accuracy report is built from. ROS-free (Eigen and the core's types).
 */

#include <Eigen/Geometry>
#include <cmath>
#include <optional>
#include <vector>

#include "beacon_landing/core/landing_estimator.hpp"

namespace beacon_landing {
namespace eval {

/*! One ground-truth pose of the base frame in the runway frame. */
struct TruthSample {
  double stamp = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

/*! What the estimator said about one camera frame, plus the slot for the best it could have said. */
struct EstimateSample {
  FrameResult result;
  /*! Cramer-Rao lower bound of the 3-D position error of this frame (metres, RMS: the square root
   *  of the trace of the bound's position block), when one has been computed. */
  std::optional<double> position_bound_m;
  /*! Beacons the detector found within a few pixels of their TRUE projection in this frame, when
   *  truth and camera were known: says when the beacons became detectable. */
  std::optional<int> detected_beacons;
};

/*! Ground truth sorted by stamp, queried between samples. */
class TruthTrajectory {
 public:
  TruthTrajectory() = default;
  /*! Sorts the samples by stamp; of samples with equal stamps the last one given wins. */
  explicit TruthTrajectory(std::vector<TruthSample> samples);

  bool empty() const { return samples_.empty(); }
  size_t size() const { return samples_.size(); }
  const std::vector<TruthSample>& samples() const { return samples_; }

  /*! The pose at \p stamp: position linear and orientation slerped between the neighbouring
   *  samples. Empty outside [first stamp, last stamp]; nothing is extrapolated. */
  std::optional<TruthSample> at(double stamp) const;

 private:
  std::vector<TruthSample> samples_;
};

/*! Horizontal distance of a runway-frame position from the landing point (the runway origin). */
double distanceToLandingPoint(const Eigen::Vector3d& position_runway);

/*! How far one estimate is from the truth at its stamp. */
struct FrameError {
  TruthSample truth;                       // interpolated at the estimate's stamp
  Eigen::Vector3d position_error_m;        // estimate - truth, runway frame
  /*! Estimate - truth of the Z-Y-X Euler angles (roll, pitch, yaw), each wrapped to (-pi, pi]. */
  Eigen::Vector3d attitude_error_rad;
  double true_distance_m = 0.0;            // distanceToLandingPoint(truth.position)

  double horizontalError() const { return position_error_m.head<2>().norm(); }
  double verticalError() const { return std::abs(position_error_m.z()); }
};

/*! The error of \p estimate, or empty when its stamp is outside the truth's time span. */
std::optional<FrameError> scoreFrame(const EstimateSample& estimate, const TruthTrajectory& truth);

struct ScoredFrame {
  EstimateSample estimate;
  FrameError error;
};

/*! Scores every estimate inside the truth's time span, in stamp order; the others are dropped. */
std::vector<ScoredFrame> associate(const std::vector<EstimateSample>& estimates,
                                   const TruthTrajectory& truth);

}  // namespace eval
}  // namespace beacon_landing
