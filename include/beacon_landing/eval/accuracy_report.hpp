#pragma once
/*! \file accuracy_report.hpp
 *  The accuracy report of one run: errors in the distance bands of the paper's Table 1, attitude
 *  error, convergence from the prior, tracking statistics, processing time and the consistency of
 *  the published covariance. Rendered as a table for people and as key=value lines for scripts.
 */

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "beacon_landing/eval/integrity_stats.hpp"
#include "beacon_landing/eval/trajectory.hpp"

namespace beacon_landing {
namespace eval {

/*! A position error below this, kept to the end of the run, counts as converged. */
constexpr double kConvergenceThresholdM = 5.0;

/*! Frames whose TRUE horizontal distance from the landing point is within centre +- half width. */
struct DistanceBand {
  double centre_m = 0.0;
  double half_width_m = 0.0;
  double paper_max_position_m = 0.0;     // the paper's Table 1 at this distance
  double paper_max_orientation_deg = 0.0;

  /*! Edges included. */
  bool contains(double distance_m) const { return std::abs(distance_m - centre_m) <= half_width_m; }
};

/*! The bands around 500 m, 100 m and 10 m, each centre +- max(10% of the centre, 5 m). */
const std::vector<DistanceBand>& paperBands();

/*! How often the error lies within 3 sigma of the published covariance, per position axis. */
struct ThreeSigmaStats {
  int frames = 0;
  std::array<int, 3> within_axis{{0, 0, 0}};  // x, y, z
  int within_all_axes = 0;

  /*! Fractions in [0, 1]; empty when no frame was counted. */
  std::optional<double> axisFraction(int axis) const;
  std::optional<double> allAxesFraction() const;
};

/*! Errors of the frames in one band. The error fields are meaningful only when frames > 0. */
struct BandStats {
  DistanceBand band;
  int frames = 0;
  double max_position_error_m = 0.0;  // 3-D
  double rms_position_error_m = 0.0;
  double max_horizontal_error_m = 0.0;
  double max_vertical_error_m = 0.0;
  double max_abs_yaw_error_deg = 0.0;
  /*! Frames of the band that carry a Cramer-Rao bound, and the RMS of those bounds. */
  int bound_frames = 0;
  double rms_position_bound_m = 0.0;
  /*! RMS position error over the same frames (those with a bound): the numerator of the ratio. */
  double rms_position_error_bound_frames_m = 0.0;
  /*! rms_position_error_bound_frames_m / rms_position_bound_m; empty without bound frames. */
  std::optional<double> errorToBoundRatio() const {
    if (bound_frames == 0 || !(rms_position_bound_m > 0.0)) return std::nullopt;
    return rms_position_error_bound_frames_m / rms_position_bound_m;
  }
  ThreeSigmaStats three_sigma;  // tracked frames of the band
};

/*! Max and RMS of an absolute angle error, degrees. */
struct AngleErrorStats {
  double max_abs_deg = 0.0;
  double rms_deg = 0.0;
};

/*! The beacons count as detectable from the first frame in which at least this many of them were
 *  detected near their true projection (EstimateSample::detected_beacons): enough for a full pose
 *  even without the IMU's attitude. */
constexpr int kDetectableBeaconsForConvergence = 4;

/*! When the position error fell below kConvergenceThresholdM for good. */
struct ConvergenceStats {
  bool converged = false;
  /*! Time is measured from the frame in which the beacons became detectable
   *  (kDetectableBeaconsForConvergence); from the first scored frame when no frame carries a
   *  detection count (then from_detectable is false). */
  bool from_detectable = false;
  /*! The beacons never became detectable: nothing to converge from (converged stays false). */
  bool never_detectable = false;
  double reference_stamp = 0.0;
  double converged_stamp = 0.0;  // stamp of the first frame of the final run below the threshold
  /*! converged_stamp - reference_stamp, 0 when the error was already below the threshold before
   *  the beacons became detectable. */
  double time_s = 0.0;
};

struct AccuracyReport {
  bool has_truth = false;
  // From the estimates alone (available without truth).
  int frames_estimated = 0;
  int frames_tracked = 0;    // state TRACKING
  int lost_episodes = 0;     // transitions into LOST (a run starting LOST counts as one)
  double first_stamp = 0.0;
  double last_stamp = 0.0;
  double processing_median_ms = 0.0;
  double processing_p99_ms = 0.0;
  double processing_max_ms = 0.0;
  // Against truth (meaningful when frames_scored > 0).
  int frames_scored = 0;     // estimates inside the truth's time span
  std::vector<BandStats> bands;
  double max_position_error_m = 0.0;
  double rms_position_error_m = 0.0;
  AngleErrorStats roll, pitch, yaw;
  ConvergenceStats convergence;
  ThreeSigmaStats three_sigma;  // all tracked frames
  IntegrityStats integrity;     // missed and false alarms of the integrity monitor
};

/*! Scores \p estimates against \p truth (which may be empty: the report then covers only what
 *  the estimates say about themselves). Estimates need not be sorted. */
AccuracyReport computeAccuracyReport(const std::vector<EstimateSample>& estimates,
                                     const TruthTrajectory& truth,
                                     const std::vector<DistanceBand>& bands = paperBands());

/*! Linear-interpolated quantile (0 <= q <= 1) of unsorted values; 0 for none. */
double quantile(std::vector<double> values, double q);

/*! The report as an aligned plain-text table with the paper's Table 1 beside the bands. */
std::string renderTable(const AccuracyReport& report);

/*! The report as `key=value` lines (keys `[a-z0-9_.]+`, values without spaces), e.g.
 *  `band.100.max_position_m=0.42`. A band without frames has its definition and `frames=0` but
 *  no statistics, and any statistic without data is left out, so a parser never meets NaN. */
std::string renderKeyValues(const AccuracyReport& report);

}  // namespace eval
}  // namespace beacon_landing
