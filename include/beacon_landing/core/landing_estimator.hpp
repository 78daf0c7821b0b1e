#pragma once
/*! \file landing_estimator.hpp
 *  The estimator core: the paper's particle filter with its lifecycle. ROS-free; the nodelet, the
 *  offline bag tool and the tests drive this one class.
 */

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "beacon_landing/core/beacon_detector.hpp"
#include "beacon_landing/core/camera_model.hpp"
#include "beacon_landing/core/estimator_config.hpp"
#include "beacon_landing/core/integrity_monitor.hpp"
#include "beacon_landing/core/sensor_samples.hpp"

namespace beacon_landing {

enum class EstimatorState { kInitializing = 0, kTracking = 1, kLost = 2 };
const char* toString(EstimatorState state);

/*! A 6-DoF pose with its covariance, order (x, y, z, roll, pitch, yaw) as in ROS messages. */
struct PoseWithCovariance {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
};

/*! What one camera frame produced. */
struct FrameResult {
  double stamp = 0.0;
  EstimatorState state = EstimatorState::kInitializing;
  PoseWithCovariance pose;                   // base frame in the runway frame
  Eigen::Vector3d velocity_runway = Eigen::Vector3d::Zero();
  Eigen::Matrix3d velocity_covariance = Eigen::Matrix3d::Identity();
  double effective_sample_size = 0.0;
  int visible_beacons = 0;
  int matched_beacons = 0;
  double mean_match_distance_px = 0.0;
  int refinement_outliers = 0;                // lights the refinement dropped as not their beacon's
  double processing_time_ms = 0.0;
  double distance_to_landing_point_m = 0.0;
  bool reseeded = false;                      // the cloud was re-seeded on this frame
  double alias_probability = 0.0;             // posterior mass of the layout's aliases (alias_monitor.hpp)
  IntegrityResult integrity;                  // consistency of this frame's lights with the estimate
};

/*! Why an input was not used; the ROS layer counts and reports these. */
enum class InputVerdict {
  kAccepted,
  kNoCamera,          // image before any camera model
  kNoImu,             // image without IMU attitude near its stamp
  kBadImage,          // size or depth does not match the camera
  kStale,             // older than the last processed input of its kind
};
const char* toString(InputVerdict verdict);

class LandingEstimator {
 public:
  /*! \p config must have passed validate(). */
  explicit LandingEstimator(const EstimatorConfig& config);
  ~LandingEstimator();
  LandingEstimator(const LandingEstimator&) = delete;
  LandingEstimator& operator=(const LandingEstimator&) = delete;

  /*! Camera intrinsics and the pose of its optical frame in the base frame. Call again when
   *  either changes; the detector's buffers are sized here, not per frame. Returns false (and
   *  keeps the previous camera) when the camera cannot work with the configuration, e.g. a
   *  detector window larger than the image; \p error names the parameter. */
  bool setCamera(const CameraModel& camera, const Eigen::Isometry3d& base_to_camera, std::string* error);
  bool hasCamera() const;

  InputVerdict addImu(const ImuSample& sample);
  InputVerdict addRange(const RangeSample& sample);
  InputVerdict addMagneticField(const MagneticSample& sample);

  /*! Detects the beacons and runs one predict-update-resample cycle at the image's stamp.
   *  Returns kAccepted and fills \p result, or says why the frame was skipped. */
  InputVerdict processImage(const GreyImageView& image, FrameResult* result);

  /*! Re-seeds the cloud around a pose (initialpose); sigma is per axis: x, y, z, yaw. */
  void reseed(const Eigen::Vector3d& position, double yaw_rad, const Eigen::Vector4d& sigma);
  /*! Back to the configured prior; forgets all buffered sensor data (time jumps). */
  void reset();
  /*! Takes the detector, filter and integrity tunables of \p config (the runway, the prior, the
   *  alias watch and the seed stay: the watch would forget what it has seen) for the next
   *  frame, keeping the particles. Validated like a start-up configuration
   *  (EstimatorConfig::validate and the camera's size); on failure nothing changes and \p error
   *  names the parameter. The particle count cannot change. */
  bool reconfigure(const EstimatorConfig& config, std::string* error);

  EstimatorState state() const;
  const std::vector<Detection>& lastDetections() const;
  /*! The particles' poses of the last frame (base in runway frame), for display. */
  void particlePoses(std::vector<Eigen::Vector3d>* positions, std::vector<double>* yaws) const;
  /*! Last stamp of any processed input, or a negative number before the first. */
  double lastStamp() const;
  const EstimatorConfig& config() const;
  const CameraModel& camera() const;
  const Eigen::Isometry3d& baseToCamera() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace beacon_landing
