#pragma once
// Test scene for the core's tests: a straight 3-degree approach over a 16-beacon runway, with
// frames that contain nothing but Gaussian dots where the beacons project. The full simulator
// (src/sim) is tested on its own; these tests need a scene whose truth is exact by construction.

#include <opencv2/core.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "beacon_landing/core/camera_model.hpp"
#include "beacon_landing/core/fast_random.hpp"
#include "beacon_landing/core/estimator_config.hpp"
#include "beacon_landing/core/geometry.hpp"

namespace beacon_landing {
namespace test {

inline CameraModel makeCamera(bool distorted = false, int width = 640, int height = 512) {
  Eigen::Matrix3d k;
  k << 900.0, 0.0, width / 2.0 - 3.5, 0.0, 905.0, height / 2.0 + 2.5, 0.0, 0.0, 1.0;
  CameraModel camera;
  std::string error;
  const std::vector<double> d = distorted ? std::vector<double>{-0.25, 0.08, 0.001, -0.0005, -0.01, 0.02, 0.0, 0.001}
                                          : std::vector<double>{};
  CameraModel::create(width, height, k,
                      distorted ? DistortionModel::kRationalPolynomial : DistortionModel::kNone, d, &camera,
                      &error);
  return camera;
}

/*! base_link -> camera optical frame: 1 m ahead, 0.2 m below, pitched down 4 degrees. */
inline Eigen::Isometry3d makeBaseToCamera() {
  Eigen::Matrix3d optical_in_base;  // columns: optical x (right), y (down), z (forward) in FLU
  optical_in_base << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(degToRad(4.0), Eigen::Vector3d::UnitY()).toRotationMatrix() * optical_in_base;
  t.translation() = Eigen::Vector3d(1.0, 0.0, -0.2);
  return t;
}

inline RunwayModel makeRunway() {
  RunwayModel r;
  r.azimuth_rad = degToRad(107.0);
  for (int i = 0; i < 8; ++i) {
    r.beacons.emplace_back(-100.0 + 100.0 * i, 12.0);
    r.beacons.emplace_back(-100.0 + 100.0 * i, -12.0);
  }
  return r;
}

/*! Pose of base_link in the runway frame on a straight 3-degree glide towards the origin. */
struct TruthPose {
  Eigen::Vector3d position;
  double yaw, pitch, roll;
  Eigen::Matrix3d rotation() const { return rotationFromYawPitchRoll(yaw, pitch, roll); }
};

inline TruthPose approachPose(double t, double start_distance = 600.0, double speed = 25.0) {
  TruthPose p;
  const double x = -start_distance + speed * t;
  p.position = Eigen::Vector3d(x, 3.0 * std::sin(0.3 * t), std::max(2.0, -x * std::tan(degToRad(3.0)) + 2.0));
  p.yaw = degToRad(0.5) * std::sin(0.2 * t);
  p.pitch = degToRad(-2.0);  // nose up (FLU: positive pitch is nose down)
  p.roll = degToRad(2.0) * std::sin(0.5 * t);
  return p;
}

/*! Draws a Gaussian dot (sigma 0.8 px) for every beacon in front of the camera. */
inline cv::Mat renderDots(const CameraModel& camera, const Eigen::Isometry3d& base_to_camera,
                          const RunwayModel& runway, const TruthPose& pose, std::mt19937* rng,
                          double noise_dn = 2.0) {
  cv::Mat image(camera.height(), camera.width(), CV_8UC1, cv::Scalar(20));
  Eigen::Isometry3d runway_base = Eigen::Isometry3d::Identity();
  runway_base.linear() = pose.rotation();
  runway_base.translation() = pose.position;
  const Eigen::Isometry3d camera_in_runway = runway_base * base_to_camera;
  std::vector<float> acc(static_cast<size_t>(image.total()), 0.0f);
  for (const auto& b : runway.beacons) {
    const Eigen::Vector3d pc = camera_in_runway.inverse() * Eigen::Vector3d(b.x(), b.y(), 0.0);
    if (pc.z() < 1.0) continue;
    const Eigen::Vector2d px = camera.projectToPixel(pc);
    const double sigma = 0.8;
    for (int y = int(px.y()) - 4; y <= int(px.y()) + 4; ++y) {
      for (int x = int(px.x()) - 4; x <= int(px.x()) + 4; ++x) {
        if (x < 0 || y < 0 || x >= image.cols || y >= image.rows) continue;
        const double dx = x - px.x(), dy = y - px.y();
        acc[static_cast<size_t>(y) * image.cols + x] += float(200.0 * std::exp(-(dx * dx + dy * dy) / (2 * sigma * sigma)));
      }
    }
  }
  // Per pixel: the filter's table-driven deviates, not std::normal_distribution, which took a
  // third of the estimator tests' time under the sanitizers.
  FastRandom noise((*rng)());
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const double v = 20.0 + acc[static_cast<size_t>(y) * image.cols + x] + noise_dn * noise.gaussian();
      image.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(std::clamp(v, 0.0, 255.0));
    }
  }
  return image;
}

}  // namespace test
}  // namespace beacon_landing
