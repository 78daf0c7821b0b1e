#pragma once
/*! \file bag_replay.hpp
 *  Plays a bag through EstimatorPipeline in header-stamp order as fast as possible, the offline
 *  twin of the nodelet's subscriptions. Part of landing_bag_eval.
 */

#include <geometry_msgs/PoseStamped.h>
#include <rosbag/bag.h>
#include <tf2/buffer_core.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "beacon_landing/eval/trajectory.hpp"
#include "beacon_landing/ros/estimator_pipeline.hpp"

namespace beacon_landing {
namespace tools {

struct BagTopics {
  std::string image = "/camera/image_raw";
  std::string info = "/camera/camera_info";
  std::string imu = "/imu/data";
  std::string range = "/altimeter";
  std::string magnetometer = "/magnetometer";
  std::string truth = "/ground_truth/pose";
};

/*! How many messages of each kind the replay saw. */
struct ReplayCounts {
  unsigned long images = 0;
  unsigned long camera_infos = 0;
  unsigned long imu = 0;
  unsigned long ranges = 0;
  unsigned long magnetic_fields = 0;
  unsigned long truth_poses = 0;
  unsigned long transforms = 0;             // from /tf_static and /tf
  unsigned long images_without_info = 0;    // no camera_info with the image's stamp
  unsigned long images_processed = 0;       // produced a FrameResult
  unsigned long messages_of_wrong_type = 0; // on one of the topics, not the expected type
  double first_stamp = 0.0;                 // header stamps of the sensor messages played
  double last_stamp = 0.0;
};

struct ReplayResult {
  std::vector<eval::EstimateSample> estimates;
  std::vector<geometry_msgs::PoseStamped> truth;
  ReplayCounts counts;
};

/*! Every transform of /tf_static and /tf in the bag, in a buffer whose cache spans the whole bag
 *  (so even non-static extrinsics stay available). */
std::shared_ptr<tf2::BufferCore> loadTransforms(const rosbag::Bag& bag, unsigned long* transform_count);

/*! Feeds the sensor topics to \p pipeline in header-stamp order. The bag is read in its own time
 *  order and re-sorted within \p reorder_window_s, so messages stamped up to that long before
 *  they were recorded still arrive in order. An image goes in with the latest camera_info of
 *  exactly its stamp, whether that info was recorded before or after it. */
/*! Called after each processed frame, while the estimator still holds that frame's camera and
 *  detections (landing_bag_eval computes the frame's Cramer-Rao bound there). */
using FrameHook = std::function<void(const EstimatorPipeline& pipeline, eval::EstimateSample* estimate)>;

ReplayResult replayBag(const rosbag::Bag& bag, const BagTopics& topics, double reorder_window_s,
                       EstimatorPipeline* pipeline, const FrameHook& on_frame = FrameHook());

/*! Only the ground-truth poses of \p topic, in bag order (read before the replay so that the
 *  frame hook can use them). */
std::vector<geometry_msgs::PoseStamped> readTruth(const rosbag::Bag& bag, const std::string& topic);

}  // namespace tools
}  // namespace beacon_landing
