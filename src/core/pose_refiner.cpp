#include "beacon_landing/core/pose_refiner.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "beacon_landing/core/geometry.hpp"
#include "beacon_landing/core/sensor_likelihoods.hpp"

namespace beacon_landing {

namespace {
constexpr double kMinDepthM = 0.2;
constexpr int kYaw = 3;
// Central-difference steps: millimetres and microradians are far below the solution's noise and
// far above double rounding at runway distances.
constexpr double kPositionStep = 1e-3;
constexpr double kAngleStep = 1e-6;
// The outlier test (worstOutlier) needs this many residuals beyond the pose's six to judge the
// others' scatter by; fewer (close in, a handful of beacons) and no light is dropped.
constexpr int kMinOutlierTestDof = 6;
// The scatter of the residuals is never taken below this: exact synthetic lights would make any
// beacon's residual of a micropixel look like an outlier. Sub-pixel centroids do not get better.
constexpr double kMinResidualScalePx = 0.05;
// ... and only while the farthest associated beacon is at most this many times as far as the
// nearest (worstOutlier says why).
constexpr double kMaxOutlierTestDepthRatio = 3.0;
// The blob-size test (dropOversizedBlobs) fits its line to at least this many lights, and takes
// slopes only between lights whose ranges differ by more than this in the logarithm: the two
// beacons of a pair at the same range tell nothing of the slope.
constexpr int kMinBlobTestLights = 6;
constexpr double kMinBlobSlopeLogSpan = 0.05;
// Two lights are peers (the same blob expected) within this difference of log range; the excess
// of a blob's second moments over its peer's is judged above this floor, and only against a peer
// whose mean variance is at least kMinPeerVariancePx2: a small blob's moments swing by up to
// 2.5 px^2 with its sub-pixel phase (default seed 1, compared at any size: 1635 honest lights
// dropped in one approach, all against peers under 1.75 px^2 and 4 against peers of 1.5 or
// more), a large one's by hundredths.
constexpr double kMaxPeerLogDepthSpan = 0.05;
constexpr double kPeerSpreadFloorPx2 = 0.1;
constexpr double kMinPeerVariancePx2 = 1.5;
// A suspect is readmitted only once its light sits within the others' typical scatter (the F
// distribution's median), not merely short of the outlier line: judged against a fit that other
// merged lights still pull, it would come back in the next frame.
constexpr double kReadmissionTail = 0.5;
constexpr double kSteps[6] = {kPositionStep, kPositionStep, kPositionStep, kAngleStep, kAngleStep, kAngleStep};

Eigen::Isometry3d bodyPose(const PoseVector& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rotationFromYawPitchRoll(p(3), p(4), p(5));
  t.translation() = p.head<3>();
  return t;
}

PoseVector difference(const PoseVector& a, const PoseVector& b) {
  PoseVector d = a - b;
  d(kYaw) = wrapAngle(d(kYaw));
  return d;
}
}  // namespace

void PoseRefiner::setGeometry(const CameraModel& camera, const Eigen::Isometry3d& base_to_camera,
                              const std::vector<Eigen::Vector2d>& beacons) {
  camera_ = &camera;
  base_to_camera_ = base_to_camera;
  beacons_ = beacons;
  association_.assign(beacons.size(), -1);
  suspect_light_.assign(beacons.size(), -1);
  suspect_.assign(beacons.size(), 0);
  associated_amplitudes_.reserve(beacons.size());
  for (auto* v : {&blob_log_depth_, &blob_log_radius_}) v->reserve(beacons.size());
  blob_beacon_.reserve(beacons.size());
  blob_spread_.reserve(beacons.size());
  blob_scratch_.reserve(beacons.size() * beacons.size() / 2 + beacons.size());
}

int PoseRefiner::associate(const Eigen::Isometry3d& prior_view, const NearestLightField& field,
                            const FrameLights& lights, const Options& options) const {
  // Each beacon takes its nearest light within the association radius. A light that a second
  // beacon also falls on (within the radius plus the light's blob diameter: two blobs closer
  // than that merge) may hold both, its centroid drawn towards the one it is not: it is left
  // out. Near the horizon a few tenths of a pixel are decimetres of height (a saturated blob on
  // short final swallowed the two beacons behind it and stood 0.7 px off).
  std::fill(association_.begin(), association_.end(), -1);
  claimants_.assign(lights.size(), 0);
  for (size_t b = 0; b < beacons_.size(); ++b) {
    Eigen::Vector2d pixel;
    if (!project(prior_view, beacons_[b], &pixel) || !camera_->idealIsInImage(pixel.x(), pixel.y())) continue;
    int light = -1;
    const double d = field.nearest(pixel.x(), pixel.y(), &light);
    if (light < 0) continue;
    const size_t l = static_cast<size_t>(light);
    if (d > options.association_radius_px + 2.0 * lights.radius_px[l]) continue;
    ++claimants_[l];
    if (d <= options.association_radius_px) association_[b] = light;
  }
  associated_amplitudes_.clear();
  for (int& a : association_) {
    if (a >= 0 && claimants_[static_cast<size_t>(a)] > 1) a = -1;
    if (a >= 0) associated_amplitudes_.push_back(lights.amplitude[static_cast<size_t>(a)]);
  }
  if (associated_amplitudes_.empty()) return 0;
  // Close in, the ground's texture resolves into faint local maxima, and one may lie within the
  // radius of a dead beacon or of a beacon the estimate projects a few pixels off: taken for the
  // beacon it cost up to 3.7 m and 0.9 deg of roll on short final (a speck a twentieth of the
  // beacons' amplitude at a dead beacon). The beacons' own lights stood at least 0.29 of the
  // median amplitude of the associated lights on the simulated approaches, texture at most 0.11.
  const auto middle = associated_amplitudes_.begin() + static_cast<std::ptrdiff_t>(associated_amplitudes_.size() / 2);
  std::nth_element(associated_amplitudes_.begin(), middle, associated_amplitudes_.end());
  const double floor = options.min_relative_amplitude * *middle;
  int associated = 0;
  for (int& a : association_) {
    if (a >= 0 && lights.amplitude[static_cast<size_t>(a)] < floor) a = -1;
    associated += a >= 0;
  }
  if (options.max_blob_growth > 0.0 || options.max_peer_spread_excess > 0.0)
    associated -= dropOversizedBlobs(prior_view, lights, options);
  return associated;
}

int PoseRefiner::dropOversizedBlobs(const Eigen::Isometry3d& prior_view, const FrameLights& lights,
                                    const Options& options) const {
  // A blob's radius falls with its range, about as a power of it. A hot spot merged into a
  // beacon's blob makes the blob larger than its range gives and draws its centroid aside: on
  // clutter seed 4's short final by 0.5-2.8 px, with 1.7-3 times the area of the same beacon's
  // twin on the other row, while every honest light stood within 0.2 px. The line
  // log radius = a + b log range is fitted robustly (Theil-Sen: the median of the pairwise
  // slopes, then the median offset). Far out the line is not fitted: the residual test judges
  // the lights instead (worstOutlier), and there every blob is a few pixels. Peers at the same
  // range are compared at every range (dropMergedPeers).
  blob_log_depth_.clear();
  blob_log_radius_.clear();
  blob_beacon_.clear();
  blob_spread_.clear();
  double min_depth = std::numeric_limits<double>::infinity(), max_depth = 0.0;
  for (size_t b = 0; b < beacons_.size(); ++b) {
    if (association_[b] < 0) continue;
    const double depth = (prior_view * Eigen::Vector3d(beacons_[b].x(), beacons_[b].y(), 0.0)).z();
    const double radius = lights.radius_px[static_cast<size_t>(association_[b])];
    if (!(depth >= kMinDepthM) || !(radius > 0.0)) continue;
    blob_log_depth_.push_back(std::log(depth));
    blob_log_radius_.push_back(std::log(radius));
    blob_beacon_.push_back(static_cast<int>(b));
    blob_spread_.push_back(lights.spread[static_cast<size_t>(association_[b])]);
    min_depth = std::min(min_depth, depth);
    max_depth = std::max(max_depth, depth);
  }
  int dropped = dropMergedPeers(options);
  const size_t n = blob_beacon_.size();
  if (!(options.max_blob_growth > 0.0) || n < static_cast<size_t>(kMinBlobTestLights) ||
      max_depth <= kMaxOutlierTestDepthRatio * min_depth)
    return dropped;
  auto median = [this]() {
    const auto middle = blob_scratch_.begin() + static_cast<std::ptrdiff_t>(blob_scratch_.size() / 2);
    std::nth_element(blob_scratch_.begin(), middle, blob_scratch_.end());
    return *middle;
  };
  blob_scratch_.clear();
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      const double span = blob_log_depth_[j] - blob_log_depth_[i];
      if (std::abs(span) > kMinBlobSlopeLogSpan) blob_scratch_.push_back((blob_log_radius_[j] - blob_log_radius_[i]) / span);
    }
  }
  if (blob_scratch_.empty()) return dropped;
  const double slope = median();
  blob_scratch_.clear();
  for (size_t i = 0; i < n; ++i) blob_scratch_.push_back(blob_log_radius_[i] - slope * blob_log_depth_[i]);
  const double offset = median();
  const double max_excess = std::log(options.max_blob_growth);
  for (size_t i = 0; i < n; ++i) {
    if (association_[static_cast<size_t>(blob_beacon_[i])] < 0) continue;  // dropped by its peer
    if (blob_log_radius_[i] - slope * blob_log_depth_[i] - offset <= max_excess) continue;
    association_[static_cast<size_t>(blob_beacon_[i])] = -1;
    ++dropped;
  }
  return dropped;
}

int PoseRefiner::dropMergedPeers(const Options& options) const {
  // The size line judges a blob against all ranges, and only close in; a light at the same range
  // as another judges it far more sharply. Merged lights draw the region out towards the
  // intruder, so the excess is looked for along every direction (the largest eigenvalue of the
  // moments' difference), not in the area: on clutter seed 4 a hot spot 1.5 px into the nearest
  // beacon's blob left its radius 1.2 times its twin's (under the line's 1.25) but put 5.5 px^2
  // of spread on the diagonal, where the twin had 0.01. Blobs too small for their moments to mean
  // anything are not compared (kMinPeerVariancePx2): compared at any size, far out the test
  // dropped hundreds of honest lights an approach, and after a 2 s blackout 5 of 10
  // re-acquisitions locked one spacing off (1 without). The pass reads every pair before it
  // drops (a light with a merged peer is not itself suspect), and a pair merged alike keeps both.
  if (!(options.max_peer_spread_excess > 0.0)) return 0;
  const size_t n = blob_beacon_.size();
  int dropped = 0;
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      if (j == i || std::abs(blob_log_depth_[i] - blob_log_depth_[j]) >= kMaxPeerLogDepthSpan) continue;
      const double peer_variance = 0.5 * blob_spread_[j].trace();
      if (peer_variance < kMinPeerVariancePx2) continue;
      const Eigen::Matrix2d excess = blob_spread_[i] - blob_spread_[j];
      const double half_trace = 0.5 * excess.trace(), half_gap = 0.5 * (excess(0, 0) - excess(1, 1));
      const double largest = half_trace + std::sqrt(half_gap * half_gap + excess(0, 1) * excess(0, 1));
      if (largest <= options.max_peer_spread_excess * peer_variance + kPeerSpreadFloorPx2) continue;
      association_[static_cast<size_t>(blob_beacon_[i])] = -1;
      ++dropped;
      break;
    }
  }
  return dropped;
}

void PoseRefiner::forgetSuspects() { std::fill(suspect_.begin(), suspect_.end(), 0); }

Eigen::Isometry3d PoseRefiner::runwayToCamera(const PoseVector& pose) const {
  return (bodyPose(pose) * base_to_camera_).inverse();
}

bool PoseRefiner::project(const Eigen::Isometry3d& runway_to_camera, const Eigen::Vector2d& beacon,
                          Eigen::Vector2d* pixel) const {
  const Eigen::Vector3d pc = runway_to_camera * Eigen::Vector3d(beacon.x(), beacon.y(), 0.0);
  if (pc.z() < kMinDepthM) return false;
  *pixel = (camera_->K() * (pc / pc.z())).head<2>();
  return true;
}

double PoseRefiner::predictedRange(const PoseVector& pose, const RangeSample& range) const {
  return predictedPlaneRange(bodyPose(pose), range);
}

PoseRefiner::Views PoseRefiner::views(const PoseVector& pose) const {
  Views v;
  v.view = runwayToCamera(pose);
  for (int k = 0; k < 6; ++k) {
    PoseVector plus = pose, minus = pose;
    plus(k) += kSteps[k];
    minus(k) -= kSteps[k];
    v.plus[k] = runwayToCamera(plus);
    v.minus[k] = runwayToCamera(minus);
  }
  return v;
}

bool PoseRefiner::beaconResidual(const Views& v, size_t beacon, const Eigen::Vector2d& light,
                                 Eigen::Vector2d* residual, Eigen::Matrix<double, 2, 6>* jacobian) const {
  Eigen::Vector2d pixel;
  if (!project(v.view, beacons_[beacon], &pixel)) return false;
  *residual = pixel - light;
  for (int k = 0; k < 6; ++k) {
    Eigen::Vector2d p_plus, p_minus;
    project(v.plus[k], beacons_[beacon], &p_plus);
    project(v.minus[k], beacons_[beacon], &p_minus);
    jacobian->col(k) = (p_plus - p_minus) / (2.0 * kSteps[k]);
  }
  return true;
}

double PoseRefiner::huberWeight(const Eigen::Vector2d& residual, const Options& options) {
  const double norm = residual.norm();
  return norm <= options.huber_px ? 1.0 : options.huber_px / norm;
}

bool PoseRefiner::solve(const PoseVector& start, const PoseVector& prior, const PoseMatrix& prior_information,
                        int associated, const FrameLights& lights, const RangeSample* range,
                        double altimeter_sigma_m, const Options& options, Fit* fit) const {
  const double pixel_weight = 1.0 / (options.centroid_sigma_px * options.centroid_sigma_px);
  PoseVector x = start;
  PoseMatrix information = prior_information;
  for (int iter = 0; iter < options.iterations; ++iter) {
    information = prior_information;
    PoseVector gradient = prior_information * difference(x, prior);
    double sum_sq = 0.0, weighted_sum_sq = 0.0;
    const Views v = views(x);  // the pose's view and its twelve neighbours', once per iteration
    for (size_t b = 0; b < beacons_.size(); ++b) {
      if (association_[b] < 0) continue;
      Eigen::Vector2d r;
      Eigen::Matrix<double, 2, 6> j;
      if (!beaconResidual(v, b, lights.ideal[static_cast<size_t>(association_[b])], &r, &j)) continue;
      const double w = huberWeight(r, options) * pixel_weight;
      information.noalias() += w * j.transpose() * j;
      gradient.noalias() += w * j.transpose() * r;
      sum_sq += r.squaredNorm();
      weighted_sum_sq += w * r.squaredNorm();
    }
    if (range != nullptr) {
      const double r = predictedRange(x, *range) - range->range;
      if (std::abs(r) < altimeterOutlierGateM(altimeter_sigma_m)) {  // a gross outlier is left out
        PoseVector j;
        for (int k = 0; k < 6; ++k) {
          PoseVector plus = x, minus = x;
          plus(k) += kSteps[k];
          minus(k) -= kSteps[k];
          j(k) = (predictedRange(plus, *range) - predictedRange(minus, *range)) / (2.0 * kSteps[k]);
        }
        const double w = 1.0 / (altimeter_sigma_m * altimeter_sigma_m);
        information.noalias() += w * j * j.transpose();
        gradient.noalias() += w * j * r;
      }
    }
    const Eigen::LDLT<PoseMatrix> solver(information);
    if (solver.info() != Eigen::Success) return false;
    const PoseVector step = -solver.solve(gradient);
    if (!step.allFinite()) return false;
    x += step;
    x(kYaw) = wrapAngle(x(kYaw));
    fit->rms_residual_px = std::sqrt(sum_sq / associated);
    fit->chi_square_px = weighted_sum_sq / pixel_weight;
    if (step.head<3>().norm() < 1e-4 && step.tail<3>().norm() < 1e-7) break;
  }
  fit->pose = x;
  fit->information = information;
  return true;
}

PoseRefiner::OutlierTest PoseRefiner::outlierTest(const Fit& fit, int associated, const Options& options) const {
  OutlierTest test;
  test.associated = associated;
  test.chi_square_px = fit.chi_square_px;
  if (!(options.outlier_probability > 0.0)) return test;
  test.covariance = fit.information.inverse();
  if (!test.covariance.allFinite()) return test;
  test.views = views(fit.pose);
  // One scatter judges every beacon only where their lights are alike: far out every beacon is
  // a blur of the same few pixels. Close in the nearest blobs are tens of pixels wide and their
  // centroids an order of magnitude noisier than the far ones', which the test would drop.
  double min_depth = std::numeric_limits<double>::infinity(), max_depth = 0.0;
  for (size_t b = 0; b < beacons_.size(); ++b) {
    if (association_[b] < 0) continue;
    const double depth = (test.views.view * Eigen::Vector3d(beacons_[b].x(), beacons_[b].y(), 0.0)).z();
    min_depth = std::min(min_depth, depth);
    max_depth = std::max(max_depth, depth);
  }
  test.applicable = max_depth <= kMaxOutlierTestDepthRatio * min_depth;
  return test;
}

double PoseRefiner::outlierRatio(const OutlierTest& test, size_t beacon, const Eigen::Vector2d& light, bool in_fit,
                                 double tail, const Options& options) const {
  // Leaving beacon b out lowers the fit's chi-square by d_b = r^T S^-1 r, S = R - J C J^T: its
  // residual's covariance once the pose's own uncertainty C (which b helped shrink) is taken out,
  // so a beacon that drags the pose onto itself still shows. A light outside the fit has the same
  // d_b with S = R + J C J^T. d_b is weighed against the scatter of the other beacons' residuals
  // (an F test, the externally studentised residual), not against centroid_sigma_px, which
  // leaves room for lens-model errors: on the simulator the lights scatter by 0.05 px, and one
  // 0.7 px off moved the fix 9 m.
  const int others = in_fit ? test.associated - 1 : test.associated;
  const int dof = 2 * others - 6;  // the other beacons' residuals less the pose
  Eigen::Vector2d r;
  Eigen::Matrix<double, 2, 6> j;
  if (dof < kMinOutlierTestDof || !beaconResidual(test.views, beacon, light, &r, &j)) return -1.0;
  const double variance = options.centroid_sigma_px * options.centroid_sigma_px;
  const Eigen::Matrix2d pose_share = j * test.covariance * j.transpose();
  const Eigen::Matrix2d s =
      (variance / huberWeight(r, options)) * Eigen::Matrix2d::Identity() + (in_fit ? -pose_share : pose_share);
  const Eigen::LLT<Eigen::Matrix2d> llt(s);
  if (llt.info() != Eigen::Success) return -1.0;  // b alone fixes part of the pose: no test for it
  const double deleted = r.dot(llt.solve(r)) * variance;  // px^2, as chi_square_px
  const double others_chi_square = in_fit ? test.chi_square_px - deleted : test.chi_square_px;
  const double scatter = std::max(others_chi_square / dof, kMinResidualScalePx * kMinResidualScalePx);
  // The F(2, dof) quantile of the tail probability.
  const double critical = 0.5 * dof * (std::pow(tail, -2.0 / dof) - 1.0);
  return 0.5 * deleted / scatter / critical;
}

int PoseRefiner::worstOutlier(const Fit& fit, int associated, const FrameLights& lights,
                              const Options& options) const {
  const OutlierTest test = outlierTest(fit, associated, options);
  if (!test.applicable) return -1;
  const double tail = options.outlier_probability / associated;  // Bonferroni over the beacons
  int worst = -1;
  double worst_ratio = 1.0;
  for (size_t b = 0; b < beacons_.size(); ++b) {
    if (association_[b] < 0) continue;
    const double ratio =
        outlierRatio(test, b, lights.ideal[static_cast<size_t>(association_[b])], true, tail, options);
    if (ratio > worst_ratio) {
      worst_ratio = ratio;
      worst = static_cast<int>(b);
    }
  }
  return worst;
}

int PoseRefiner::setAsideSuspects(int associated, const Options& options) {
  std::fill(suspect_light_.begin(), suspect_light_.end(), -1);
  if (!(options.outlier_probability > 0.0)) return 0;
  // Robust fits break down past half their data: the others stay in, for the loop to judge.
  const int max_set_aside = std::min(associated / 2, associated - options.min_associated);
  int set_aside = 0;
  for (size_t b = 0; b < beacons_.size() && set_aside < max_set_aside; ++b) {
    if (!suspect_[b] || association_[b] < 0) continue;
    suspect_light_[b] = association_[b];
    association_[b] = -1;
    ++set_aside;
  }
  return set_aside;
}

int PoseRefiner::readmitSuspects(const Fit& fit, int associated, const FrameLights& lights, const Options& options) {
  const OutlierTest test = outlierTest(fit, associated, options);
  int readmitted = 0;
  for (size_t b = 0; b < beacons_.size(); ++b) {
    if (suspect_light_[b] < 0) continue;
    const size_t light = static_cast<size_t>(suspect_light_[b]);
    // Judged against the fit's others as the loop judges the fit's own lights, but at the
    // readmission tail (kReadmissionTail), stricter than the outlier line.
    if (test.applicable && outlierRatio(test, b, lights.ideal[light], false, kReadmissionTail, options) > 1.0) continue;
    association_[b] = suspect_light_[b];
    suspect_light_[b] = -1;
    suspect_[b] = 0;
    ++readmitted;
  }
  return readmitted;
}

RefinementResult PoseRefiner::refine(const PoseVector& prior, const PoseMatrix& prior_covariance,
                                     const NearestLightField& field, const FrameLights& lights, const RangeSample* range,
                                     double altimeter_sigma_m, const Options& options) {
  RefinementResult result;
  result.pose = prior;
  result.covariance = prior_covariance;
  if (camera_ == nullptr) return result;

  const Eigen::Isometry3d prior_view = runwayToCamera(prior);
  result.associated = associate(prior_view, field, lights, options);
  if (result.associated < options.min_associated) return result;

  const PoseMatrix prior_information = prior_covariance.inverse();
  if (!prior_information.allFinite()) return result;
  // The suspects of earlier frames are left out of the first fit and judged against it: a hot
  // spot merged into a blob stays merged for seconds, and with several such lights in one frame
  // each inflates the scatter the others are judged by, so that one frame's test finds none
  // (clutter seed 8: five of sixteen beacons merged for 8 s, the fix held 7 m off along the
  // line of sight).
  int set_aside = setAsideSuspects(result.associated, options);
  result.associated -= set_aside;
  Fit fit;
  if (!solve(prior, prior, prior_information, result.associated, lights, range, altimeter_sigma_m, options, &fit))
    return result;
  if (set_aside > 0) {
    const int readmitted = readmitSuspects(fit, result.associated, lights, options);
    set_aside -= readmitted;
    result.associated += readmitted;
    if (readmitted > 0 && !solve(fit.pose, prior, prior_information, result.associated, lights, range,
                                 altimeter_sigma_m, options, &fit))
      return result;
  }
  result.outliers = set_aside;
  // A beacon whose light is not its own (a hot spot next to it, the two blobs merged) pulls the
  // whole fit: far out, one such light 1.8 px off moved the fix 20 m along the line of sight
  // (clutter seed 3). The worst one is dropped and the fit redone while it stands out.
  for (int dropped = 0; options.outlier_probability > 0.0 && dropped < options.max_outliers &&
                        result.associated > options.min_associated;
       ++dropped) {
    const int worst = worstOutlier(fit, result.associated, lights, options);
    if (worst < 0) break;
    association_[static_cast<size_t>(worst)] = -1;
    suspect_[static_cast<size_t>(worst)] = 1;
    --result.associated;
    ++result.outliers;
    if (!solve(fit.pose, prior, prior_information, result.associated, lights, range, altimeter_sigma_m, options,
               &fit))
      return result;
  }
  result.pose = fit.pose;
  result.rms_residual_px = fit.rms_residual_px;
  result.covariance = fit.information.inverse();
  result.converged = result.covariance.allFinite();
  return result;
}

}  // namespace beacon_landing
