#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "beacon_landing/core/geometry.hpp"
#include "beacon_landing/sim/approach_generator.hpp"
#include "beacon_landing/sim/ir_renderer.hpp"
#include "beacon_landing/sim/mounts.hpp"
#include "beacon_landing/sim/simulation_run.hpp"

namespace beacon_landing {
namespace sim {
namespace {

CameraModel makeCamera(const CameraConfig& config) {
  CameraModel camera;
  std::string error;
  EXPECT_TRUE(makeCameraModel(config, &camera, &error)) << error;
  return camera;
}

/*! A camera that sees only its lights: no background, noise, fixed pattern or blooming. */
CameraConfig cleanCamera() {
  CameraConfig config;
  config.bits = 16;
  config.read_noise = 0.0;
  config.full_well_electrons = 1e15;
  config.fixed_pattern_gain_sigma = 0.0;
  config.fixed_pattern_offset_sigma = 0.0;
  config.blooming_fraction = 0.0;
  return config;
}

SceneConfig blackScene() {
  SceneConfig scene;
  scene.sky_horizon_level = scene.sky_zenith_level = scene.ground_level = scene.runway_level = 0.0;
  return scene;
}

Eigen::Vector2d centroid(const cv::Mat& image, const Eigen::Vector2d& around, int half_window) {
  double sum = 0.0, sx = 0.0, sy = 0.0;
  for (int v = static_cast<int>(around.y()) - half_window; v <= static_cast<int>(around.y()) + half_window; ++v) {
    for (int u = static_cast<int>(around.x()) - half_window; u <= static_cast<int>(around.x()) + half_window; ++u) {
      const double value = image.at<std::uint16_t>(v, u);
      sum += value;
      sx += value * u;
      sy += value * v;
    }
  }
  return Eigen::Vector2d(sx, sy) / sum;
}

/*! Renders one beacon placed so that it projects to each requested sub-pixel position and
 *  checks the intensity centroid against CameraModel::projectToPixel. */
void expectUnbiasedCentroids(const CameraConfig& config) {
  const CameraModel camera = makeCamera(config);
  IrRenderer renderer(camera, config, blackScene(), SiteConfig(), 1);
  const Eigen::Matrix3d k_inverse = camera.K().inverse();
  const std::vector<Eigen::Vector2d> targets = {
      {320.0, 256.0}, {320.25, 256.5}, {100.37, 80.81}, {555.5, 421.13}, {40.9, 470.42}, {601.7, 33.25}};
  for (const Eigen::Vector2d& target : targets) {
    const Eigen::Vector2d ideal = camera.pixelToIdeal(target);
    const Eigen::Vector3d ray = k_inverse * Eigen::Vector3d(ideal.x(), ideal.y(), 1.0);
    const double range = 400.0;
    std::vector<PointSource> sources = {{range * ray.normalized(), 1.0, 0.15}};
    // Total signal ~1 full scale: peaks well below saturation.
    sources[0].power_w = range * range / config.responsivity * std::exp(range / 5000.0);
    FrameContent content;
    content.sources = &sources;
    cv::Mat image;
    renderer.render(content, &image);
    const Eigen::Vector2d projected = camera.projectToPixel(sources[0].position);
    ASSERT_LT((projected - target).norm(), 1e-6);
    const Eigen::Vector2d measured = centroid(image, projected, 6);
    EXPECT_NEAR(measured.x(), projected.x(), 0.1) << "target " << target.transpose();
    EXPECT_NEAR(measured.y(), projected.y(), 0.1) << "target " << target.transpose();
    double peak;
    cv::minMaxLoc(image, nullptr, &peak);
    EXPECT_LT(peak, 0.6 * renderer.maxDigitalNumber()) << "must not saturate";
    EXPECT_GT(peak, 0.1 * renderer.maxDigitalNumber());
  }
}

TEST(IrRenderer, BeaconCentroidsMatchTheProjectionWithoutDistortion) {
  CameraConfig config = cleanCamera();
  config.distortion_model = "none";
  config.distortion.clear();
  expectUnbiasedCentroids(config);
}

TEST(IrRenderer, BeaconCentroidsMatchTheProjectionThroughAStrongLens) {
  CameraConfig config = cleanCamera();
  config.distortion_model = "rational_polynomial";
  config.distortion = {0.25, -0.02, 0.0005, -0.0003, 0.0, 0.5, 0.03, 0.0};
  config.fx = config.fy = 600.0;
  config.cx = 322.4;
  config.cy = 251.9;
  config.psf_sigma_px = 1.1;
  expectUnbiasedCentroids(config);
}

TEST(IrRenderer, SaturatedBeaconBloomsAlongItsColumn) {
  CameraConfig config = cleanCamera();
  config.bits = 8;
  config.blooming_fraction = 0.2;
  const CameraModel camera = makeCamera(config);
  IrRenderer renderer(camera, config, blackScene(), SiteConfig(), 1);
  std::vector<PointSource> sources = {{Eigen::Vector3d(0.0, 0.0, 60.0), 30.0, 0.15}};
  FrameContent content;
  content.sources = &sources;
  cv::Mat image;
  renderer.render(content, &image);
  const Eigen::Vector2d centre = camera.projectToPixel(sources[0].position);
  const int u = static_cast<int>(std::lround(centre.x())), v = static_cast<int>(std::lround(centre.y()));
  EXPECT_EQ(image.at<std::uint8_t>(v, u), 255);
  int column_saturated = 0, row_saturated = 0;
  for (int d = -40; d <= 40; ++d) {
    column_saturated += image.at<std::uint8_t>(v + d, u) == 255;
    row_saturated += image.at<std::uint8_t>(v, u + d) == 255;
  }
  EXPECT_GT(column_saturated, row_saturated + 10) << "the spill runs along the column";

  // Halving the exposure halves the charge: the streak gets shorter.
  renderer.setExposure(0.5);
  renderer.render(content, &image);
  int shorter = 0;
  for (int d = -40; d <= 40; ++d) shorter += image.at<std::uint8_t>(v + d, u) == 255;
  EXPECT_LT(shorter, column_saturated);
}

TEST(IrRenderer, GroundTextureIsFixedToTheGround) {
  CameraConfig config = cleanCamera();
  SceneConfig scene;
  scene.visibility_m = 1e6;  // no haze: only the geometry changes between frames
  const CameraModel camera = makeCamera(config);
  IrRenderer renderer(camera, config, scene, SiteConfig(), 1);
  // Looking straight down from 60 m, far to the side of the runway.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(2000.0, 300.0, 60.0);
  FrameContent content;
  content.runway_from_camera = pose;
  cv::Mat first, repeated, shifted;
  renderer.render(content, &first);
  // The texture tiles every 512 m: one tile further the view is identical ...
  content.runway_from_camera.translation().x() += 512.0;
  renderer.render(content, &repeated);
  // (up to texels at float rounding boundaries)
  cv::Mat differs;
  cv::compare(cv::abs(first - repeated) + cv::abs(repeated - first), 2, differs, cv::CMP_GT);
  EXPECT_LT(cv::countNonZero(differs), static_cast<int>(first.total() / 200));
  // ... while a few metres change it, and the content moved: a shifted crop matches again.
  content.runway_from_camera.translation().x() -= 512.0 - 6.0;
  renderer.render(content, &shifted);
  EXPECT_GT(cv::norm(first, shifted, cv::NORM_L1) / first.total(), 20.0);
  // Looking down with optical y = -runway y... 6 m along runway x is 6 * fx / 60 = 90 px along -u.
  const cv::Rect a(200, 100, 200, 300), b(200 - 90, 100, 200, 300);
  EXPECT_LT(cv::norm(first(a), shifted(b), cv::NORM_L1) / a.area(), 8.0);
}

// Frame time is the benchmark's business (bench/), not a unit test's: this checks what comes out.
TEST(IrRenderer, RendersTheBeaconsOfAnApproach) {
  const Scenario scenario;
  const CameraModel camera = makeCamera(scenario.camera);
  IrRenderer renderer(camera, scenario.camera, scenario.scene, scenario.site, 1);
  const Trajectory trajectory = generateApproach(scenario, 1);
  std::vector<PointSource> sources;
  for (const Eigen::Vector2d& b : scenario.beacons.positions) sources.push_back({Eigen::Vector3d(b.x(), b.y(), 0.0), 30.0, 0.15});
  cv::Mat image;
  for (int i = 0; i < 30; i += 10) {
    const TrajectoryState state = trajectory.at(1.0 * i);
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.linear() = state.orientation.toRotationMatrix();
    base.translation() = state.position;
    FrameContent content;
    content.runway_from_camera = base * baseFromCameraOptical(scenario.camera.mount);
    content.sources = &sources;
    renderer.render(content, &image);
    ASSERT_EQ(image.type(), CV_8UC1);
    EXPECT_EQ(image.cols, camera.width());
    EXPECT_EQ(image.rows, camera.height());
    double brightest = 0.0;
    cv::minMaxLoc(image, nullptr, &brightest);
    EXPECT_GT(brightest, cv::mean(image)[0] + 50.0) << "no beacon stands out at t = " << i << " s";
  }
}

}  // namespace
}  // namespace sim
}  // namespace beacon_landing
