#include "beacon_landing/sim/closed_loop_exposure.hpp"

#include "beacon_landing/sim/core_samples.hpp"

namespace beacon_landing {
namespace sim {

ClosedLoopExposure::ClosedLoopExposure(SimulationRun* run, const EstimatorConfig& estimator_config,
                                       const ExposureConfig& exposure_config, SimulationSink* inner)
    : run_(run),
      inner_(inner),
      estimator_(estimator_config),
      controller_(exposure_config),
      frame_exposure_(run->scenario().camera.exposure) {
  if (exposure_config.enabled) run_->setExposure(controller_.command());
}

void ClosedLoopExposure::onStaticTransforms(double stamp, const std::vector<StaticTransform>& transforms) {
  for (const StaticTransform& t : transforms) {
    const std::string& frame = t.child_frame;
    if (frame == FrameNames::kCamera) base_from_camera_ = t.base_from_child;
    if (frame == FrameNames::kImu) base_from_imu_ = Eigen::Quaterniond(t.base_from_child.linear());
    if (frame == FrameNames::kAltimeter) base_from_altimeter_ = t.base_from_child;
    if (frame == FrameNames::kMagnetometer) base_from_magnetometer_ = Eigen::Quaterniond(t.base_from_child.linear());
  }
  if (inner_) inner_->onStaticTransforms(stamp, transforms);
}

void ClosedLoopExposure::onImage(double stamp, const cv::Mat& image, const CameraModel& camera) {
  if (!camera_set_ && error_.empty()) {
    camera_set_ = estimator_.setCamera(camera, base_from_camera_, &error_);
  }
  // The exposure this frame was rendered with: the command in force before this frame.
  frame_exposure_ = controller_.config().enabled ? controller_.command() : run_->scenario().camera.exposure;
  GreyImageView view;
  view.data = image.data;
  view.width = image.cols;
  view.height = image.rows;
  view.step = image.step[0];
  view.bits_per_pixel = image.depth() == CV_16U ? 16 : 8;
  view.stamp = stamp;
  has_result_ = camera_set_ && estimator_.processImage(view, &result_) == InputVerdict::kAccepted;
  observation_ = camera_set_ ? analyzer_.analyze(view, estimator_.lastDetections(),
                                                 estimator_.config().detector.significant_bits)
                             : ExposureObservation();
  const double command = controller_.update(observation_, has_result_ ? &result_ : nullptr);
  if (controller_.config().enabled) run_->setExposure(command);
  if (inner_) inner_->onImage(stamp, image, camera);
}

void ClosedLoopExposure::onImu(double stamp, const ImuReading& reading) {
  estimator_.addImu(toImuSample(stamp, reading, base_from_imu_));
  if (inner_) inner_->onImu(stamp, reading);
}

void ClosedLoopExposure::onRange(double stamp, const RangeReading& reading) {
  RangeSample sample;
  if (toRangeSample(stamp, reading, base_from_altimeter_, &sample)) estimator_.addRange(sample);
  if (inner_) inner_->onRange(stamp, reading);
}

void ClosedLoopExposure::onMagneticField(double stamp, const MagneticReading& reading) {
  estimator_.addMagneticField(toMagneticSample(stamp, reading, base_from_magnetometer_));
  if (inner_) inner_->onMagneticField(stamp, reading);
}

void ClosedLoopExposure::onGroundTruth(double stamp, const TrajectoryState& truth) {
  if (inner_) inner_->onGroundTruth(stamp, truth);
}

}  // namespace sim
}  // namespace beacon_landing
