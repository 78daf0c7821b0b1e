#include "beacon_landing/core/pose_refiner.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "beacon_landing/core/geometry.hpp"

namespace beacon_landing {

namespace {
constexpr double kMinDepthM = 0.2;
constexpr int kYaw = 3;
// Central-difference steps: millimetres and microradians are far below the solution's noise and
// far above double rounding at runway distances.
constexpr double kPositionStep = 1e-3;
constexpr double kAngleStep = 1e-6;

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
  associated_amplitudes_.reserve(beacons.size());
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
  return associated;
}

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
  const Eigen::Isometry3d sensor = bodyPose(pose) * range.base_to_sensor;
  const Eigen::Vector3d axis = sensor.linear() * Eigen::Vector3d::UnitX();
  return axis.z() < -1e-3 ? sensor.translation().z() / -axis.z() : 1e9;
}

RefinementResult PoseRefiner::refine(const PoseVector& prior, const PoseMatrix& prior_covariance,
                                     const NearestLightField& field, const FrameLights& lights, const RangeSample* range,
                                     double altimeter_sigma_m, const Options& options) const {
  RefinementResult result;
  result.pose = prior;
  result.covariance = prior_covariance;
  if (camera_ == nullptr) return result;

  const Eigen::Isometry3d prior_view = runwayToCamera(prior);
  result.associated = associate(prior_view, field, lights, options);
  if (result.associated < options.min_associated) return result;

  const PoseMatrix prior_information = prior_covariance.inverse();
  if (!prior_information.allFinite()) return result;
  const double pixel_weight = 1.0 / (options.centroid_sigma_px * options.centroid_sigma_px);
  const double steps[6] = {kPositionStep, kPositionStep, kPositionStep, kAngleStep, kAngleStep, kAngleStep};

  PoseVector x = prior;
  PoseMatrix information = prior_information;
  for (int iter = 0; iter < options.iterations; ++iter) {
    information = prior_information;
    PoseVector gradient = prior_information * difference(x, prior);
    double sum_sq = 0.0;
    // The views of the pose and of its twelve central-difference neighbours, once per iteration.
    const Eigen::Isometry3d view = runwayToCamera(x);
    Eigen::Isometry3d view_plus[6], view_minus[6];
    for (int k = 0; k < 6; ++k) {
      PoseVector plus = x, minus = x;
      plus(k) += steps[k];
      minus(k) -= steps[k];
      view_plus[k] = runwayToCamera(plus);
      view_minus[k] = runwayToCamera(minus);
    }
    for (size_t b = 0; b < beacons_.size(); ++b) {
      if (association_[b] < 0) continue;
      Eigen::Vector2d pixel;
      if (!project(view, beacons_[b], &pixel)) continue;
      const Eigen::Vector2d r = pixel - lights.ideal[static_cast<size_t>(association_[b])];
      Eigen::Matrix<double, 2, 6> j;
      for (int k = 0; k < 6; ++k) {
        Eigen::Vector2d p_plus, p_minus;
        project(view_plus[k], beacons_[b], &p_plus);
        project(view_minus[k], beacons_[b], &p_minus);
        j.col(k) = (p_plus - p_minus) / (2.0 * steps[k]);
      }
      const double norm = r.norm();
      const double huber = norm <= options.huber_px ? 1.0 : options.huber_px / norm;
      information.noalias() += huber * pixel_weight * j.transpose() * j;
      gradient.noalias() += huber * pixel_weight * j.transpose() * r;
      sum_sq += r.squaredNorm();
    }
    if (range != nullptr) {
      const double r = predictedRange(x, *range) - range->range;
      if (std::abs(r) < 5.0 * altimeter_sigma_m + 1.0) {  // a gross outlier is left out
        PoseVector j;
        for (int k = 0; k < 6; ++k) {
          PoseVector plus = x, minus = x;
          plus(k) += steps[k];
          minus(k) -= steps[k];
          j(k) = (predictedRange(plus, *range) - predictedRange(minus, *range)) / (2.0 * steps[k]);
        }
        const double w = 1.0 / (altimeter_sigma_m * altimeter_sigma_m);
        information.noalias() += w * j * j.transpose();
        gradient.noalias() += w * j * r;
      }
    }
    const Eigen::LDLT<PoseMatrix> solver(information);
    if (solver.info() != Eigen::Success) return result;
    const PoseVector step = -solver.solve(gradient);
    if (!step.allFinite()) return result;
    x += step;
    x(kYaw) = wrapAngle(x(kYaw));
    result.rms_residual_px = std::sqrt(sum_sq / result.associated);
    if (step.head<3>().norm() < 1e-4 && step.tail<3>().norm() < 1e-7) break;
  }
  result.pose = x;
  result.covariance = information.inverse();
  result.converged = result.covariance.allFinite();
  return result;
}

}  // namespace beacon_landing
