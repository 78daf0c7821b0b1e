#pragma once
/*! \file estimator_pipeline.hpp
 *  ROS messages in, core estimator out: validates every message, resolves extrinsics through a
 *  tf2::BufferCore, converts to the core's samples and drives LandingEstimator. It owns no node
 *  handle, so the nodelet (live tf listener) and the offline bag tool (BufferCore filled from the
 *  bag's /tf and /tf_static) run exactly the same code.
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

namespace beacon_landing {

struct PipelineOptions {
  std::string runway_frame = "runway";
  std::string base_frame = "base_link";
  /*! Used when tf has no base -> camera transform (after camera_tf_wait_s). */
  bool has_camera_fallback = false;
  Eigen::Isometry3d camera_fallback = Eigen::Isometry3d::Identity();
  double camera_tf_wait_s = 2.0;
  /*! Images further than this ahead of the newest IMU sample are rejected. */
  double max_future_s = 0.5;
  /*! A stamp this far behind the last one is a time jump (bag loop): the estimator resets. */
  double time_jump_s = 1.0;
};

/*! Why a message was rejected, as counted in diagnostics. */
struct RejectionCounters {
  std::map<std::string, unsigned long> by_reason;  // "imu: NaN in orientation" -> count
  unsigned long total = 0;
};

class EstimatorPipeline {
 public:
  /*! Reports each rejection: (input topic's role, e.g. "imu", human-readable reason). The
   *  nodelet throttles these into NODELET_WARN; the bag tool prints them rate-limited. */
  using RejectionHandler = std::function<void(const std::string& input, const std::string& reason)>;

  EstimatorPipeline(const EstimatorConfig& config, const PipelineOptions& options,
                    std::shared_ptr<const tf2::BufferCore> tf, RejectionHandler on_reject);

  void onImu(const sensor_msgs::Imu& msg);
  void onRange(const sensor_msgs::Range& msg);
  void onMagneticField(const sensor_msgs::MagneticField& msg);
  /*! initialpose: must be in the runway frame and finite. */
  void onInitialPose(const geometry_msgs::PoseWithCovarianceStamped& msg);
  /*! Returns true and fills \p result when the frame was processed. */
  bool onImage(const sensor_msgs::Image& image, const sensor_msgs::CameraInfo& info,
               FrameResult* result);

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
