#include "beacon_landing/eval/accuracy_report.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "beacon_landing/core/geometry.hpp"

namespace beacon_landing {
namespace eval {
namespace {

/*! An error magnitude for max and RMS: a non-finite one (a broken estimate) counts as infinitely
 *  bad instead of vanishing in std::max. */
double magnitude(double error) {
  const double absolute = std::abs(error);
  return std::isfinite(absolute) ? absolute : std::numeric_limits<double>::infinity();
}

/*! Root mean square of a stream of values. */
class RmsAccumulator {
 public:
  void add(double value) {
    sum_of_squares_ += value * value;
    ++count_;
  }
  int count() const { return count_; }
  double rms() const { return count_ > 0 ? std::sqrt(sum_of_squares_ / count_) : 0.0; }

 private:
  double sum_of_squares_ = 0.0;
  int count_ = 0;
};

/*! Counts a tracked frame into the 3-sigma statistics; a non-finite or negative variance never
 *  contains the error. */
void addToThreeSigma(const ScoredFrame& frame, ThreeSigmaStats* stats) {
  if (frame.estimate.result.state != EstimatorState::kTracking) return;
  ++stats->frames;
  bool all_within = true;
  for (int axis = 0; axis < 3; ++axis) {
    const double variance = frame.estimate.result.pose.covariance(axis, axis);
    const double error = std::abs(frame.error.position_error_m(axis));
    const bool within = std::isfinite(variance) && variance >= 0.0 && error <= 3.0 * std::sqrt(variance);
    if (within) {
      ++stats->within_axis[axis];
    } else {
      all_within = false;
    }
  }
  if (all_within) ++stats->within_all_axes;
}

BandStats scoreBand(const DistanceBand& band, const std::vector<ScoredFrame>& frames) {
  BandStats stats;
  stats.band = band;
  RmsAccumulator position_rms;
  RmsAccumulator bound_rms;
  RmsAccumulator error_with_bound_rms;
  for (const ScoredFrame& frame : frames) {
    if (!band.contains(frame.error.true_distance_m)) continue;
    const double position_error = magnitude(frame.error.position_error_m.norm());
    stats.max_position_error_m = std::max(stats.max_position_error_m, position_error);
    stats.max_horizontal_error_m =
        std::max(stats.max_horizontal_error_m, magnitude(frame.error.horizontalError()));
    stats.max_vertical_error_m = std::max(stats.max_vertical_error_m, magnitude(frame.error.verticalError()));
    stats.max_abs_yaw_error_deg =
        std::max(stats.max_abs_yaw_error_deg, radToDeg(magnitude(frame.error.attitude_error_rad.z())));
    position_rms.add(position_error);
    if (frame.estimate.position_bound_m) {
      bound_rms.add(*frame.estimate.position_bound_m);
      error_with_bound_rms.add(position_error);
    }
    addToThreeSigma(frame, &stats.three_sigma);
  }
  stats.frames = position_rms.count();
  stats.rms_position_error_m = position_rms.rms();
  stats.bound_frames = bound_rms.count();
  stats.rms_position_bound_m = bound_rms.rms();
  stats.rms_position_error_bound_frames_m = error_with_bound_rms.rms();
  return stats;
}

AngleErrorStats angleStats(const std::vector<ScoredFrame>& frames, int axis) {
  AngleErrorStats stats;
  RmsAccumulator rms;
  for (const ScoredFrame& frame : frames) {
    const double error_deg = radToDeg(magnitude(frame.error.attitude_error_rad(axis)));
    stats.max_abs_deg = std::max(stats.max_abs_deg, error_deg);
    rms.add(error_deg);
  }
  stats.rms_deg = rms.rms();
  return stats;
}

/*! The stamp from which convergence is timed (see ConvergenceStats); \p frames sorted by stamp
 *  and not empty. */
void convergenceReference(const std::vector<ScoredFrame>& frames, ConvergenceStats* stats) {
  stats->reference_stamp = frames.front().estimate.result.stamp;
  for (const ScoredFrame& frame : frames) {
    if (!frame.estimate.detected_beacons) continue;
    if (!stats->from_detectable) stats->never_detectable = true;
    stats->from_detectable = true;
    if (*frame.estimate.detected_beacons >= kDetectableBeaconsForConvergence) {
      stats->never_detectable = false;
      stats->reference_stamp = frame.estimate.result.stamp;
      return;
    }
  }
}

/*! \p frames sorted by stamp and not empty. */
ConvergenceStats convergence(const std::vector<ScoredFrame>& frames) {
  ConvergenceStats stats;
  convergenceReference(frames, &stats);
  if (stats.never_detectable) return stats;
  // The final run below the threshold starts after the last frame that is not below it (NaN
  // errors are not below anything).
  size_t run_start = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    if (!(frames[i].error.position_error_m.norm() < kConvergenceThresholdM)) run_start = i + 1;
  }
  if (run_start < frames.size()) {
    stats.converged = true;
    stats.converged_stamp = frames[run_start].estimate.result.stamp;
    stats.time_s = std::max(0.0, stats.converged_stamp - stats.reference_stamp);
  }
  return stats;
}

/*! The statistics that need no truth: frame counts, LOST episodes and processing time. */
void addEstimateStatistics(std::vector<EstimateSample> estimates, AccuracyReport* report) {
  report->frames_estimated = static_cast<int>(estimates.size());
  if (estimates.empty()) return;
  std::stable_sort(estimates.begin(), estimates.end(),
                   [](const EstimateSample& a, const EstimateSample& b) {
                     return a.result.stamp < b.result.stamp;
                   });
  report->first_stamp = estimates.front().result.stamp;
  report->last_stamp = estimates.back().result.stamp;
  std::vector<double> processing_ms;
  processing_ms.reserve(estimates.size());
  EstimatorState previous = EstimatorState::kInitializing;
  for (const EstimateSample& estimate : estimates) {
    const EstimatorState state = estimate.result.state;
    if (state == EstimatorState::kTracking) ++report->frames_tracked;
    if (state == EstimatorState::kLost && previous != EstimatorState::kLost) ++report->lost_episodes;
    previous = state;
    processing_ms.push_back(estimate.result.processing_time_ms);
  }
  report->processing_median_ms = quantile(processing_ms, 0.5);
  report->processing_p99_ms = quantile(processing_ms, 0.99);
  report->processing_max_ms = quantile(processing_ms, 1.0);
}

}  // namespace

const std::vector<DistanceBand>& paperBands() {
  // Table 1 of Khithov et al. (2015): max linear and orientation deviation at 500, 100, 10 m.
  static const std::vector<DistanceBand> bands = [] {
    std::vector<DistanceBand> result;
    const double centres[] = {500.0, 100.0, 10.0};
    const double paper_position_m[] = {4.12, 1.52, 0.15};
    const double paper_orientation_deg[] = {5.3, 1.5, 0.1};
    for (int i = 0; i < 3; ++i) {
      result.push_back(DistanceBand{centres[i], std::max(0.1 * centres[i], 5.0), paper_position_m[i],
                                    paper_orientation_deg[i]});
    }
    return result;
  }();
  return bands;
}

std::optional<double> ThreeSigmaStats::axisFraction(int axis) const {
  if (frames == 0) return std::nullopt;
  return static_cast<double>(within_axis[axis]) / frames;
}

std::optional<double> ThreeSigmaStats::allAxesFraction() const {
  if (frames == 0) return std::nullopt;
  return static_cast<double>(within_all_axes) / frames;
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double position = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const size_t below = static_cast<size_t>(std::floor(position));
  const size_t above = std::min(below + 1, values.size() - 1);
  const double fraction = position - static_cast<double>(below);
  return values[below] + fraction * (values[above] - values[below]);
}

AccuracyReport computeAccuracyReport(const std::vector<EstimateSample>& estimates,
                                     const TruthTrajectory& truth,
                                     const std::vector<DistanceBand>& bands) {
  AccuracyReport report;
  report.has_truth = !truth.empty();
  addEstimateStatistics(estimates, &report);

  const std::vector<ScoredFrame> scored = associate(estimates, truth);
  report.frames_scored = static_cast<int>(scored.size());
  for (const DistanceBand& band : bands) report.bands.push_back(scoreBand(band, scored));
  if (scored.empty()) return report;

  RmsAccumulator position_rms;
  for (const ScoredFrame& frame : scored) {
    const double position_error = magnitude(frame.error.position_error_m.norm());
    report.max_position_error_m = std::max(report.max_position_error_m, position_error);
    position_rms.add(position_error);
    addToThreeSigma(frame, &report.three_sigma);
  }
  report.rms_position_error_m = position_rms.rms();
  report.roll = angleStats(scored, 0);
  report.pitch = angleStats(scored, 1);
  report.yaw = angleStats(scored, 2);
  report.convergence = convergence(scored);
  report.integrity = computeIntegrityStats(scored);
  return report;
}

}  // namespace eval
}  // namespace beacon_landing
