#include "beacon_landing/eval/trajectory.hpp"

#include <algorithm>

#include "beacon_landing/core/geometry.hpp"

namespace beacon_landing {
namespace eval {

TruthTrajectory::TruthTrajectory(std::vector<TruthSample> samples) {
  std::stable_sort(samples.begin(), samples.end(),
                   [](const TruthSample& a, const TruthSample& b) { return a.stamp < b.stamp; });
  for (TruthSample& sample : samples) {
    sample.orientation.normalize();
    if (!samples_.empty() && samples_.back().stamp == sample.stamp) {
      samples_.back() = sample;
    } else {
      samples_.push_back(sample);
    }
  }
}

std::optional<TruthSample> TruthTrajectory::at(double stamp) const {
  if (samples_.empty() || stamp < samples_.front().stamp || stamp > samples_.back().stamp) {
    return std::nullopt;
  }
  const auto after = std::upper_bound(
      samples_.begin(), samples_.end(), stamp,
      [](double t, const TruthSample& sample) { return t < sample.stamp; });
  if (after == samples_.end()) return samples_.back();  // stamp == last stamp
  const TruthSample& before = *(after - 1);
  const double fraction = (stamp - before.stamp) / (after->stamp - before.stamp);
  TruthSample interpolated;
  interpolated.stamp = stamp;
  interpolated.position = before.position + fraction * (after->position - before.position);
  interpolated.orientation = before.orientation.slerp(fraction, after->orientation);
  return interpolated;
}

double distanceToLandingPoint(const Eigen::Vector3d& position_runway) {
  return position_runway.head<2>().norm();
}

std::optional<FrameError> scoreFrame(const EstimateSample& estimate, const TruthTrajectory& truth) {
  const FrameResult& result = estimate.result;
  const std::optional<TruthSample> true_pose = truth.at(result.stamp);
  if (!true_pose) return std::nullopt;

  const YawPitchRoll estimated_euler =
      yawPitchRollFromRotation(result.pose.orientation.normalized().toRotationMatrix());
  const YawPitchRoll true_euler = yawPitchRollFromRotation(true_pose->orientation.toRotationMatrix());

  FrameError error;
  error.truth = *true_pose;
  error.position_error_m = result.pose.position - true_pose->position;
  error.attitude_error_rad = Eigen::Vector3d(wrapAngle(estimated_euler.roll - true_euler.roll),
                                             wrapAngle(estimated_euler.pitch - true_euler.pitch),
                                             wrapAngle(estimated_euler.yaw - true_euler.yaw));
  error.true_distance_m = distanceToLandingPoint(true_pose->position);
  return error;
}

std::vector<ScoredFrame> associate(const std::vector<EstimateSample>& estimates,
                                   const TruthTrajectory& truth) {
  std::vector<ScoredFrame> scored;
  scored.reserve(estimates.size());
  for (const EstimateSample& estimate : estimates) {
    if (std::optional<FrameError> error = scoreFrame(estimate, truth)) {
      scored.push_back(ScoredFrame{estimate, *error});
    }
  }
  std::stable_sort(scored.begin(), scored.end(), [](const ScoredFrame& a, const ScoredFrame& b) {
    return a.estimate.result.stamp < b.estimate.result.stamp;
  });
  return scored;
}

}  // namespace eval
}  // namespace beacon_landing
