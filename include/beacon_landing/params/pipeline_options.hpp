#pragma once
/*! \file pipeline_options.hpp
 *  The ROS-side settings of the estimator (frames, extrinsics fallback, time handling, output).
 *  Plain data without ROS types, so the YAML loader and offline tools can fill them too.
 */

#include <Eigen/Geometry>
#include <string>

#include "beacon_landing/core/approach_guidance.hpp"

namespace beacon_landing {

/*! What EstimatorPipeline needs to turn messages into core samples. */
struct PipelineOptions {
  std::string runway_frame = "runway";
  std::string base_frame = "base_link";
  /*! Used when tf has no base -> camera transform (after camera_tf_wait_s). */
  bool has_camera_fallback = false;
  Eigen::Isometry3d camera_fallback = Eigen::Isometry3d::Identity();
  double camera_tf_wait_s = 2.0;
  /*! Images further than this ahead of the newest stamp of any input are rejected. */
  double max_future_s = 0.5;
  /*! A stamp this far behind the last one is a time jump (bag loop): the estimator resets. */
  double time_jump_s = 1.0;
};

/*! Expected rate of one input: below min or above max is a WARN in diagnostics. */
struct RateRange {
  double min_hz = 0.0;
  double max_hz = 0.0;
};

/*! The nodelet's diagnostic_updater tasks (keys diagnostics/...). */
struct DiagnosticsOptions {
  std::string hardware_id = "none";
  RateRange camera{15.0, 60.0};
  RateRange imu{50.0, 1000.0};
  RateRange altimeter{5.0, 100.0};
  RateRange magnetometer{5.0, 200.0};
  /*! now - header.stamp of each input outside [min, max]: WARN (a clock or a queue problem). */
  double min_stamp_delay_s = -0.05;
  double max_stamp_delay_s = 0.25;
  /*! Position sigma (sqrt of the trace) above these: WARN, ERROR. */
  double position_sigma_warn_m = 5.0;
  double position_sigma_error_m = 25.0;
};

/*! What the nodelet publishes and how. */
struct OutputOptions {
  /*! Empty: tf runway -> base_frame. Set: tf runway -> odom_frame, as amcl publishes map -> odom. */
  std::string odom_frame;
  bool publish_tf = true;
  /*! runway -> odom is future-dated by this much so that consumers can interpolate. */
  double transform_tolerance_s = 0.1;
  /*! Cap on ~particles messages per second; 0 publishes every frame. */
  double particles_rate_hz = 5.0;
  /*! Images without camera_info for this long give a warning naming both topics. */
  double camera_info_warn_s = 3.0;
  /*! The glide path and localizer of ~guidance. */
  GuidanceConfig guidance;
  DiagnosticsOptions diagnostics;
};

}  // namespace beacon_landing
