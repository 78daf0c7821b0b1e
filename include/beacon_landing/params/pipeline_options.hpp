#pragma once
/*! \file pipeline_options.hpp
 *  The ROS-side settings of the estimator (frames, extrinsics fallback, time handling, output).
 *  Plain data without ROS types, so the YAML loader and offline tools can fill them too.
 */

#include <Eigen/Geometry>
#include <string>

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
};

}  // namespace beacon_landing
