#pragma once
/*! \file closed_loop_exposure.hpp
 *  The camera's exposure in closed loop, without ROS: a sink that feeds every event of a
 *  SimulationRun to a LandingEstimator (readings converted the way the ROS adapters convert the
 *  messages), runs the saturation analysis and the exposure law on each frame and hands the
 *  command back to the run for the next frame, then passes the event on to an inner sink (a bag,
 *  a test's recorder). With exposure/enabled false it only observes: the fixed-exposure baseline
 *  runs the very same code.
 */

#include <memory>
#include <string>

#include "beacon_landing/core/exposure_controller.hpp"
#include "beacon_landing/core/landing_estimator.hpp"
#include "beacon_landing/core/saturation_analyzer.hpp"
#include "beacon_landing/sim/simulation_run.hpp"

namespace beacon_landing {
namespace sim {

class ClosedLoopExposure : public SimulationSink {
 public:
  /*! \p run receives the commands; \p inner (may be null) every event after it was processed. */
  ClosedLoopExposure(SimulationRun* run, const EstimatorConfig& estimator_config,
                     const ExposureConfig& exposure_config, SimulationSink* inner);

  void onStaticTransforms(double stamp, const std::vector<StaticTransform>& transforms) override;
  void onImage(double stamp, const cv::Mat& image, const CameraModel& camera) override;
  void onImu(double stamp, const ImuReading& reading) override;
  void onRange(double stamp, const RangeReading& reading) override;
  void onMagneticField(double stamp, const MagneticReading& reading) override;
  void onGroundTruth(double stamp, const TrajectoryState& truth) override;

  /*! False after a camera the estimator refused (the reason in error()); frames are then skipped. */
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  const LandingEstimator& estimator() const { return estimator_; }
  const ExposureController& controller() const { return controller_; }
  /*! Of the frame just passed to the inner sink. */
  const ExposureObservation& lastObservation() const { return observation_; }
  const FrameResult* lastResult() const { return has_result_ ? &result_ : nullptr; }
  /*! The exposure the frame just passed on was taken with. */
  double lastFrameExposure() const { return frame_exposure_; }

 private:
  SimulationRun* run_;
  SimulationSink* inner_;
  LandingEstimator estimator_;
  ExposureController controller_;
  SaturationAnalyzer analyzer_;
  bool camera_set_ = false;
  std::string error_;
  Eigen::Quaterniond base_from_imu_ = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond base_from_magnetometer_ = Eigen::Quaterniond::Identity();
  Eigen::Isometry3d base_from_altimeter_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d base_from_camera_ = Eigen::Isometry3d::Identity();
  ExposureObservation observation_;
  FrameResult result_;
  bool has_result_ = false;
  double frame_exposure_ = 1.0;
};

}  // namespace sim
}  // namespace beacon_landing
