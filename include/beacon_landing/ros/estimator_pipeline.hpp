#pragma once
/*! \file estimator_pipeline.hpp
 *  ROS messages in, core estimator out: validates every message, resolves extrinsics through a
 *  tf2::BufferCore, converts to the core's samples and drives LandingEstimator. It owns no node
 *  handle, so the nodelet (live tf listener) and the offline bag tool (BufferCore filled from the
 *  bag's /tf and /tf_static) run exactly the same code. Nothing throws out of it: every problem
 *  becomes a counted rejection passed to the RejectionHandler.
 */

#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/MagneticField.h>
#include <sensor_msgs/Range.h>
#include <tf2/buffer_core.h>

#include <Eigen/Geometry>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "beacon_landing/core/landing_estimator.hpp"
#include "beacon_landing/params/pipeline_options.hpp"

namespace beacon_landing {

/*! Why messages were not used, as counted in diagnostics. Keys are "input: reason" with a fixed
 *  wording per case (values go to the log only), so the maps stay small. */
struct RejectionCounters {
  std::map<std::string, unsigned long> by_reason;  // "imu: non-finite value" -> count
  unsigned long total = 0;
  /*! Readings that carry no measurement by definition (REP-117 +inf, out of range): counted
   *  here, never reported as errors. */
  std::map<std::string, unsigned long> ignored_by_reason;
};

class EstimatorPipeline {
 public:
  /*! Reports each rejection: (input topic's role, e.g. "imu", human-readable reason). The
   *  nodelet throttles these into NODELET_WARN; the bag tool prints them rate-limited. */
  using RejectionHandler = std::function<void(const std::string& input, const std::string& reason)>;

  EstimatorPipeline(const EstimatorConfig& config, const PipelineOptions& options,
                    std::shared_ptr<const tf2::BufferCore> tf, RejectionHandler on_reject);

  /*! Events worth one log line that are not rejections: a time-jump reset, switching to the
   *  camera_fallback extrinsics, a re-seed from initialpose. Same signature as rejections. */
  void setNoticeHandler(RejectionHandler on_notice);

  /*! Called after each time-jump reset, e.g. to clear the node's tf buffer at once (tf2_ros's
   *  listener notices the jump only later, from ros::Time, and meanwhile logs TF_OLD_DATA for
   *  the first transforms the node publishes on the new time line). */
  void setTimeJumpHandler(std::function<void()> on_time_jump);

  void onImu(const sensor_msgs::Imu& msg);
  void onRange(const sensor_msgs::Range& msg);
  void onMagneticField(const sensor_msgs::MagneticField& msg);
  /*! initialpose: must be in the runway frame and finite. */
  void onInitialPose(const geometry_msgs::PoseWithCovarianceStamped& msg);
  /*! Returns true and fills \p result when the frame was processed. */
  bool onImage(const sensor_msgs::Image& image, const sensor_msgs::CameraInfo& info, FrameResult* result);
  /*! The grey view the last processed frame was estimated from (exposure control reads it).
   *  Points into that image message or into the pipeline's conversion buffer: valid while the
   *  message lives and until the next onImage. */
  const GreyImageView& lastFrame() const;

  /*! The newest accepted IMU body rate in the base frame and its covariance (for the twist of
   *  ~odom); false before the first IMU sample. */
  bool lastBodyRate(Eigen::Vector3d* rate, Eigen::Matrix3d* covariance) const;

  /*! Number of resets caused by time jumping back (looping bags). */
  unsigned long timeJumpResets() const;
  const RejectionCounters& rejections() const;
  const LandingEstimator& estimator() const;
  LandingEstimator& estimator();
  const PipelineOptions& options() const;

 private:
  class Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace beacon_landing
