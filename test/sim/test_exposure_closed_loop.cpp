// The exposure law in closed loop on the simulator (config/scenarios/long_range_exposure.yaml):
// with the controller the beacons stay detectable from 1500 m to touchdown; with a fixed exposure
// they are lost, far (exposure 1: too faint) or near (exposure 25: saturated and bloomed). Frames
// at 10 Hz instead of 25 to keep the three runs CI-fast; the law's steps are per frame, so this is
// the harder case.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <memory>
#include <string>

#include "beacon_landing/params/config_loader.hpp"
#include "beacon_landing/params/yaml_parameter_reader.hpp"
#include "beacon_landing/sim/closed_loop_exposure.hpp"
#include "beacon_landing/sim/estimator_params.hpp"
#include "beacon_landing/sim/mounts.hpp"
#include "frame_recorder.hpp"

namespace beacon_landing {
namespace sim {
namespace {

constexpr double kFrameRateHz = 10.0;
constexpr int kRequiredBeacons = 4;          // a frame is good with this many (or all visible) found
constexpr double kMatchRadiusPx = 2.0;       // plus half the emitter's image diameter
constexpr double kImageMarginPx = 3.0;       // beacons this close to the edge are not counted

// Bands of the true along-track distance to the landing point.
constexpr std::array<double, 6> kBandEdgesM = {1500.0, 1000.0, 500.0, 200.0, 50.0, 0.0};
constexpr int kBands = static_cast<int>(kBandEdgesM.size()) - 1;

struct BandStats {
  int frames = 0;
  int good_frames = 0;
  double exposure_sum = 0.0;
  double centroid_error_sum_px = 0.0;  // over the beacons found
  int beacons_found = 0;
  double blob_sum_px = 0.0;            // largest saturated blob per frame
  double fraction() const { return frames > 0 ? static_cast<double>(good_frames) / frames : 0.0; }
};

/*! Counts, per distance band, the frames with enough visible beacons detected near their true
 *  projection. */
class DetectabilityRecorder : public test::FrameRecorder {
 public:
  explicit DetectabilityRecorder(const SimulationRun& run)
      : run_(run), base_from_camera_(baseFromCameraOptical(run.scenario().camera.mount)) {}

  void onImage(double, const cv::Mat&, const CameraModel& camera) override {
    const double along_track_m = -truth_.position.x();
    if (truth_.t > run_.trajectory().touchdownTime() || along_track_m > kBandEdgesM.front()) return;
    int band = 0;
    while (band + 1 < kBands && along_track_m < kBandEdgesM[static_cast<size_t>(band) + 1]) ++band;
    Eigen::Isometry3d runway_from_base = Eigen::Isometry3d::Identity();
    runway_from_base.linear() = truth_.orientation.toRotationMatrix();
    runway_from_base.translation() = truth_.position;
    const Eigen::Isometry3d camera_from_runway = (runway_from_base * base_from_camera_).inverse();
    const std::vector<Detection>& detections = loop_->estimator().lastDetections();
    int visible = 0, found = 0;
    double errors = 0.0;
    for (const PointSource& beacon : run_.litBeacons()) {
      const Eigen::Vector3d p = camera_from_runway * beacon.position;
      if (p.z() < 1.0) continue;
      const Eigen::Vector2d pixel = camera.projectToPixel(p);
      if (pixel.x() < kImageMarginPx || pixel.y() < kImageMarginPx || pixel.x() > camera.width() - 1 - kImageMarginPx ||
          pixel.y() > camera.height() - 1 - kImageMarginPx)
        continue;
      ++visible;
      const double radius = kMatchRadiusPx + 0.5 * camera.fx() * beacon.diameter_m / p.z();
      double nearest = radius * 2.0;
      for (const Detection& d : detections) nearest = std::min(nearest, (Eigen::Vector2d(d.u, d.v) - pixel).norm());
      if (nearest <= radius) {
        ++found;
        errors += nearest;
      }
    }
    if (visible == 0) return;
    BandStats& stats = bands_[static_cast<size_t>(band)];
    ++stats.frames;
    stats.good_frames += found >= std::min(kRequiredBeacons, visible);
    stats.exposure_sum += loop_->lastFrameExposure();
    stats.centroid_error_sum_px += errors;
    stats.beacons_found += found;
    stats.blob_sum_px += loop_->lastObservation().largest_saturated_blob_px;
  }

  const std::array<BandStats, kBands>& bands() const { return bands_; }

 private:
  const SimulationRun& run_;
  Eigen::Isometry3d base_from_camera_;
  std::array<BandStats, kBands> bands_;
};

/*! Good-frame fraction per band of one run; \p fixed_exposure <= 0 runs the controller. The run
 *  ends at touchdown, or after \p duration_s when positive. */
std::array<BandStats, kBands> runApproach(double fixed_exposure, const std::string& label, double duration_s = 0.0) {
  Scenario scenario;
  std::string error;
  EXPECT_TRUE(loadScenario(std::string(BEACON_LANDING_SOURCE_DIR) + "/config/scenarios/long_range_exposure.yaml",
                           &scenario, &error))
      << error;
  scenario.camera.rate_hz = kFrameRateHz;
  if (fixed_exposure > 0.0) scenario.camera.exposure = fixed_exposure;
  std::unique_ptr<SimulationRun> run = SimulationRun::create(scenario, 1, &error);
  EXPECT_TRUE(run) << error;
  if (!run) return {};
  YamlParameterReader reader;
  EstimatorConfig estimator_config;
  EXPECT_TRUE(YamlParameterReader::fromString(estimatorParametersYaml(scenario, run->trajectory(), 1), "sim", &reader,
                                              &error) &&
              loadEstimatorConfig(reader, &estimator_config, &error))
      << error;
  ExposureConfig exposure_config;
  exposure_config.enabled = fixed_exposure <= 0.0;

  DetectabilityRecorder recorder(*run);
  ClosedLoopExposure loop(run.get(), estimator_config, exposure_config, &recorder);
  recorder.setLoop(&loop);
  run->run(&loop, duration_s > 0.0 ? duration_s : run->trajectory().touchdownTime() + 0.5);
  EXPECT_TRUE(loop.ok()) << loop.error();

  std::printf("%s:", label.c_str());
  for (int b = 0; b < kBands; ++b) {
    const BandStats& s = recorder.bands()[static_cast<size_t>(b)];
    if (s.frames == 0) continue;
    std::printf("\n  %4.0f-%4.0f m: %5.1f %% good of %3d frames, mean exposure %6.3g, centroid error %.2f px, "
                "largest saturated blob %3.0f px",
                kBandEdgesM[static_cast<size_t>(b)], kBandEdgesM[static_cast<size_t>(b) + 1], 100.0 * s.fraction(),
                s.frames, s.frames > 0 ? s.exposure_sum / s.frames : 0.0,
                s.beacons_found > 0 ? s.centroid_error_sum_px / s.beacons_found : 0.0,
                s.frames > 0 ? s.blob_sum_px / s.frames : 0.0);
  }
  std::printf("\n");
  return recorder.bands();
}

TEST(ExposureClosedLoop, BeaconsStayDetectableFrom1500MetresToTouchdown) {
  const std::array<BandStats, kBands> controlled = runApproach(0.0, "closed loop");
  // Only the far band matters for exposure 1: its first 500 m (20 s at 25 m/s).
  const std::array<BandStats, kBands> fixed_low = runApproach(1.0, "fixed exposure 1", 20.0);
  const std::array<BandStats, kBands> fixed_high = runApproach(25.0, "fixed exposure 25");
  for (int b = 0; b < kBands; ++b) {
    ASSERT_GT(controlled[static_cast<size_t>(b)].frames, 0) << "band " << b << " has no frames";
    EXPECT_GE(controlled[static_cast<size_t>(b)].fraction(), 0.9) << "closed loop, band " << b;
  }
  // Exposure 1 is blind at long range; exposure 25 sees the far beacons, but close in their
  // saturated cores bloom along whole columns and the lights are lost.
  EXPECT_LT(fixed_low.front().fraction(), 0.5);
  EXPECT_GE(fixed_high.front().fraction(), 0.9);
  EXPECT_LT(fixed_high.back().fraction(), 0.5);
}

}  // namespace
}  // namespace sim
}  // namespace beacon_landing
