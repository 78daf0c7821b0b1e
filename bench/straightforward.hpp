#pragma once
/*! \file straightforward.hpp
 *  The yardstick: the paper implemented the obvious way with OpenCV, per frame
 *   - full-frame local mean and standard deviation with cv::boxFilter (image and its square),
 *   - threshold at mean + k * std and a 3x3 local-maximum test (cv::dilate),
 *   - a full-frame cv::distanceTransform of the binary light map,
 *   - every particle scored by projecting the beacons through its ground-plane homography and
 *     summing D / (D + P) looked up in the distance image.
 *  Lookups are at ideal (undistorted) projections in the raw image, as the naive version would
 *  do; the cost of the work is what matters here, not its last pixel of accuracy.
 */

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <vector>

namespace beacon_landing {
namespace bench {

struct StraightforwardParticle {
  double x, y, z, yaw;
};

class Straightforward {
 public:
  Straightforward(const Eigen::Matrix3d& k, const Eigen::Isometry3d& base_to_camera,
                  std::vector<Eigen::Vector2d> beacons, int window_px, double k_sigma, double p_px,
                  double max_distance_px);

  /*! One frame: detection, distance image, scores of every particle into \p log_weights.
   *  Returns the number of lights found. */
  int process(const cv::Mat& image, double roll, double pitch,
              const std::vector<StraightforwardParticle>& particles, std::vector<double>* log_weights);

 private:
  Eigen::Matrix3d k_;
  Eigen::Isometry3d base_to_camera_;
  std::vector<Eigen::Vector2d> beacons_;
  int window_px_;
  double k_sigma_, p_px_, max_distance_px_;
  cv::Mat f32_, sq_, mean_, mean_sq_, stddev_, threshold_, dilated_, lights_, distance_;
};

}  // namespace bench
}  // namespace beacon_landing
