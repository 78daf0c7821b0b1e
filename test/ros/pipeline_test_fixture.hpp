#pragma once
/*! \file pipeline_test_fixture.hpp
 *  EstimatorPipeline with a tf2::BufferCore, the real core and the SyntheticScene, no master:
 *  the fixture of the pipeline gtests (test_estimator_pipeline, test_pipeline_bad_input).
 */
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "beacon_landing/core/geometry.hpp"
#include "beacon_landing/ros/estimator_pipeline.hpp"
#include "synthetic_scene.hpp"

namespace beacon_landing {
namespace test {

constexpr double kStampOffset = 1000.0;  // the scene's t = 0 on the message clock

inline EstimatorConfig testConfig() {
  EstimatorConfig config;
  config.runway.azimuth_rad = degToRad(75.0);
  config.runway.beacons = {{-300, 0}, {-150, 0},  {0, 15},   {0, -15},
                           {300, 15}, {300, -15}, {600, 15}, {600, -15}};
  config.filter.particle_count = 1000;
  // The INS prior is off the scene's true start (-1000, 0, 52) by 67 m and 4 m.
  config.prior.x = -1060.0;
  config.prior.y = 30.0;
  config.prior.z = 56.0;
  return config;
}

class PipelineTest : public ::testing::Test {
 protected:
  explicit PipelineTest(bool with_camera_tf = true) : scene_(testConfig().runway, "base_link") {
    tf_ = std::make_shared<tf2::BufferCore>();
    for (const auto& transform : scene_.staticTransforms()) {
      if (with_camera_tf || transform.child_frame_id != SyntheticScene::kCameraFrame) {
        tf_->setTransform(transform, "test", true);
      }
    }
  }

  void makePipeline(const PipelineOptions& options = PipelineOptions()) {
    pipeline_ = std::make_unique<EstimatorPipeline>(
        testConfig(), options, tf_, [this](const std::string& input, const std::string& reason) {
          messages_.push_back(input + ": " + reason);
        });
    pipeline_->setNoticeHandler(
        [this](const std::string&, const std::string& text) { notices_.push_back(text); });
  }

  /*! Feeds IMU at 100 Hz, altimeter at 20 Hz and frames at 10 Hz over scene time [t0, t1);
   *  returns the number of frames processed. */
  int feed(double t0, double t1, double stamp_offset = kStampOffset) {
    int processed = 0;
    for (int tick = static_cast<int>(std::lround(t0 * 100)); tick < std::lround(t1 * 100); ++tick) {
      const double t = tick / 100.0;
      const ros::Time stamp(stamp_offset + t);
      if (imu_on_) pipeline_->onImu(scene_.imu(t, stamp));
      if (tick % 5 == 0) pipeline_->onRange(scene_.altimeter(t, stamp));
      if (tick % 10 == 0) {
        ++frames_fed_;
        sensor_msgs::Image image = scene_.image(t, stamp);
        if (spoil_image_) spoil_image_(&image);
        if (pipeline_->onImage(image, scene_.cameraInfo(stamp), &result_)) {
          ++processed;
          states_.push_back(result_.state);
        }
      }
    }
    return processed;
  }

  unsigned long count(const std::string& key) const {
    const auto& by_reason = pipeline_->rejections().by_reason;
    const auto found = by_reason.find(key);
    return found == by_reason.end() ? 0 : found->second;
  }

  SyntheticScene scene_;
  std::shared_ptr<tf2::BufferCore> tf_;
  std::unique_ptr<EstimatorPipeline> pipeline_;
  std::vector<std::string> messages_, notices_;
  FrameResult result_;
  int frames_fed_ = 0;
  // Fault injection for feed(): IMU off, frames altered before they go in.
  bool imu_on_ = true;
  std::function<void(sensor_msgs::Image*)> spoil_image_;
  std::vector<EstimatorState> states_;  // of each processed frame
};

}  // namespace test
}  // namespace beacon_landing
