#include "straightforward.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "beacon_landing/core/geometry.hpp"

namespace beacon_landing {
namespace bench {

Straightforward::Straightforward(const Eigen::Matrix3d& k, const Eigen::Isometry3d& base_to_camera,
                                 std::vector<Eigen::Vector2d> beacons, int window_px, double k_sigma,
                                 double p_px, double max_distance_px)
    : k_(k),
      base_to_camera_(base_to_camera),
      beacons_(std::move(beacons)),
      window_px_(window_px),
      k_sigma_(k_sigma),
      p_px_(p_px),
      max_distance_px_(max_distance_px) {}

int Straightforward::process(const cv::Mat& image, double roll, double pitch,
                             const std::vector<StraightforwardParticle>& particles,
                             std::vector<double>* log_weights) {
  // Local statistics over the whole frame.
  image.convertTo(f32_, CV_32F, 1.0 / 255.0);
  cv::multiply(f32_, f32_, sq_);
  const cv::Size window(window_px_, window_px_);
  cv::boxFilter(f32_, mean_, CV_32F, window, cv::Point(-1, -1), true, cv::BORDER_REFLECT);
  cv::boxFilter(sq_, mean_sq_, CV_32F, window, cv::Point(-1, -1), true, cv::BORDER_REFLECT);
  cv::multiply(mean_, mean_, stddev_);
  cv::subtract(mean_sq_, stddev_, stddev_);
  cv::max(stddev_, 0.0, stddev_);
  cv::sqrt(stddev_, stddev_);
  cv::scaleAdd(stddev_, k_sigma_, mean_, threshold_);
  // Lights: above the threshold and the maximum of their 3x3 neighbourhood.
  cv::dilate(f32_, dilated_, cv::Mat());
  lights_.create(image.size(), CV_8UC1);
  int count = 0;
  for (int r = 0; r < image.rows; ++r) {
    const float* v = f32_.ptr<float>(r);
    const float* t = threshold_.ptr<float>(r);
    const float* d = dilated_.ptr<float>(r);
    std::uint8_t* out = lights_.ptr<std::uint8_t>(r);
    for (int c = 0; c < image.cols; ++c) {
      const bool light = v[c] > t[c] && v[c] >= d[c];
      out[c] = light ? 0 : 255;  // distanceTransform measures to the zero pixels
      count += light;
    }
  }
  cv::distanceTransform(lights_, distance_, cv::DIST_L2, cv::DIST_MASK_PRECISE);

  // Score: per particle the homography of the runway plane, 16 lookups.
  const Eigen::Matrix3d r_runway_tilt = rotationFromYawPitchRoll(0.0, pitch, roll);
  const Eigen::Matrix3d r_base_camera = base_to_camera_.linear();
  const Eigen::Vector3d t_base_camera = base_to_camera_.translation();
  const double max_d = max_distance_px_;
  const double unseen_cost = max_d / (max_d + p_px_);
  log_weights->resize(particles.size());
  for (size_t i = 0; i < particles.size(); ++i) {
    const StraightforwardParticle& p = particles[i];
    const Eigen::Matrix3d r_runway_base = Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * r_runway_tilt;
    const Eigen::Matrix3d r_runway_camera = r_runway_base * r_base_camera;
    const Eigen::Vector3d t_runway_camera = Eigen::Vector3d(p.x, p.y, p.z) + r_runway_base * t_base_camera;
    const Eigen::Matrix3d r_camera_runway = r_runway_camera.transpose();
    Eigen::Matrix3d h;
    h.col(0) = r_camera_runway.col(0);
    h.col(1) = r_camera_runway.col(1);
    h.col(2) = -r_camera_runway * t_runway_camera;
    h = k_ * h;
    double cost = 0.0;
    for (const Eigen::Vector2d& b : beacons_) {
      const Eigen::Vector3d q = h * Eigen::Vector3d(b.x(), b.y(), 1.0);
      if (!(q.z() > 0.0)) {
        cost += unseen_cost;
        continue;
      }
      const double u = q.x() / q.z(), v = q.y() / q.z();
      const int iu = static_cast<int>(std::lround(u)), iv = static_cast<int>(std::lround(v));
      if (iu < 0 || iv < 0 || iu >= distance_.cols || iv >= distance_.rows) {
        cost += unseen_cost;
        continue;
      }
      const double d = std::min(max_d, static_cast<double>(distance_.at<float>(iv, iu)));
      cost += d / (d + p_px_);
    }
    (*log_weights)[i] = -cost;
  }
  return count;
}

}  // namespace bench
}  // namespace beacon_landing
