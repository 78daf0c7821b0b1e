#pragma once
/*! \file ir_renderer.hpp
 *  The forward infrared camera: raw (distorted) images of point sources over a sky/ground
 *  background. Signals are in full scales (1 = saturation at the sensor's full well). Beacons
 *  are Gaussian PSFs integrated over each pixel's area (erf), so their intensity centroid is
 *  unbiased; close up the emitter's own image is convolved in. Saturated charge blooms along the
 *  column. The ground texture is fixed to the runway plane and seen through each pixel's
 *  undistorted ray, so it moves with the scene. Everything per camera is precomputed; a frame
 *  allocates nothing once the output image exists.
 */

#include <Eigen/Geometry>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "beacon_landing/core/camera_model.hpp"
#include "beacon_landing/sim/ground_texture.hpp"
#include "beacon_landing/sim/scenario.hpp"

namespace beacon_landing {
namespace sim {

/*! A light on the ground (beacon or hot spot) in the runway frame. */
struct PointSource {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double power_w = 0.0;
  double diameter_m = 0.0;
};

/*! A light that lives in the image, not the world (a glint): raw pixel and total signal. */
struct ImageSpot {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  double signal = 0.0;  // integrated, in full scales
};

/*! What one frame shows. */
struct FrameContent {
  Eigen::Isometry3d runway_from_camera = Eigen::Isometry3d::Identity();  // optical frame
  const std::vector<PointSource>* sources = nullptr;
  const std::vector<ImageSpot>* spots = nullptr;
  bool blinding = false;      // sun glare saturating most of the image
  bool lens_covered = false;  // no light reaches the sensor: a dark frame
};

class IrRenderer {
 public:
  /*! Precomputes the per-pixel rays, the fixed-pattern noise (drawn from \p seed), the ground
   *  texture and the lookup tables. */
  IrRenderer(const CameraModel& camera, const CameraConfig& config, const SceneConfig& scene,
             const SiteConfig& site, std::uint64_t seed);

  /*! Relative exposure multiplier applied from the next frame on. */
  void setExposure(double exposure) { exposure_ = exposure; }
  double exposure() const { return exposure_; }

  /*! Renders into \p image (CV_8UC1 for 8 bits, CV_16UC1 holding 12 significant bits for 16),
   *  reusing its buffer when it already has the right size and type. */
  void render(const FrameContent& content, cv::Mat* image);

  const CameraModel& camera() const { return camera_; }
  /*! Largest digital number of the output (255 or 4095). */
  int maxDigitalNumber() const { return max_dn_; }

 private:
  void renderBackground(const Eigen::Isometry3d& runway_from_camera);
  void splat(const Eigen::Vector2d& pixel, double sigma_px, double total_signal);
  void bloomColumn(int column);
  template <typename Pixel>
  void digitise(cv::Mat* image);

  CameraModel camera_;
  CameraConfig config_;
  SceneConfig scene_;
  SiteConfig site_;
  GroundTexture texture_;
  double exposure_ = 1.0;
  int max_dn_ = 255;
  int width_ = 0, height_ = 0;

  std::vector<float> rays_;          // unit ray per pixel in the optical frame, xyz interleaved
  std::vector<float> ray_angle_;     // angular size of each pixel, rad
  std::vector<float> gain_;          // fixed-pattern gain per pixel
  std::vector<float> offset_;        // fixed-pattern offset per pixel, full scales
  std::vector<float> glare_;         // sun glare, full scales at exposure 1
  std::vector<float> haze_table_;    // transmission exp(-range / visibility) by range
  float haze_table_step_m_ = 1.0f;
  std::vector<float> normal_table_;  // standard normal deviates for per-pixel noise
  std::uint32_t noise_state_ = 1;

  std::vector<float> signal_;        // per frame, full scales
  std::vector<float> column_spill_;  // blooming scratch, one column
  std::vector<char> column_touched_; // columns that may hold saturated pixels
  std::vector<double> weights_x_, weights_y_;
};

}  // namespace sim
}  // namespace beacon_landing
