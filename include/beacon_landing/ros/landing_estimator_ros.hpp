#pragma once
/*! \file landing_estimator_ros.hpp
 *  The estimator's ROS interface: parameters, subscriptions, publications, tf and diagnostics
 *  around an EstimatorPipeline. The nodelet and the standalone node both construct this class.
 *
 *  Callbacks must be serialised (the nodelet's single-threaded node handles, or ros::spin()).
 */

#include <beacon_landing/BeaconDetections.h>
#include <beacon_landing/EstimatorStatus.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <image_transport/image_transport.h>
#include <image_transport/subscriber_filter.h>
#include <message_filters/subscriber.h>
#include <message_filters/time_synchronizer.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <chrono>
#include <map>
#include <memory>
#include <string>

#include "beacon_landing/core/exposure_controller.hpp"
#include "beacon_landing/core/saturation_analyzer.hpp"
#include "beacon_landing/ros/estimator_pipeline.hpp"
#include "beacon_landing/ros/estimator_reconfigure.hpp"
#include "beacon_landing/ros/input_diagnostics.hpp"
#include "beacon_landing/ros/latency_window.hpp"
#include "beacon_landing/ros/output_messages.hpp"

namespace beacon_landing {

class LandingEstimatorRos {
 public:
  /*! \p name is the nodelet's (or node's) name, used as the logger name. */
  LandingEstimatorRos(const ros::NodeHandle& nh, const ros::NodeHandle& private_nh, std::string name);
  ~LandingEstimatorRos();

  /*! Loads and validates the parameters, then subscribes and advertises. On a bad parameter it
   *  logs which one, touches nothing and returns false. */
  bool start();

  /*! For the NODELET_* logging macros. */
  const std::string& getName() const { return name_; }

 private:
  using SteadyClock = std::chrono::steady_clock;

  void onCamera(const sensor_msgs::ImageConstPtr& image, const sensor_msgs::CameraInfoConstPtr& info);
  void onImu(const sensor_msgs::ImuConstPtr& msg);
  void onRange(const sensor_msgs::RangeConstPtr& msg);
  void onMagneticField(const sensor_msgs::MagneticFieldConstPtr& msg);
  void onInitialPose(const geometry_msgs::PoseWithCovarianceStampedConstPtr& msg);

  void publishFrame(const sensor_msgs::Image& image, const FrameResult& result,
                    SteadyClock::time_point callback_entry);
  void publishTransform(const std_msgs::Header& header, const FrameResult& result);
  void publishParticles(const std_msgs::Header& header);
  void publishDebugImage(const sensor_msgs::ImageConstPtr& image, const FrameResult& result);
  /*! The exposure law on the frame just processed; ~exposure_command. */
  void publishExposure(const FrameResult& result);

  void onRejection(const std::string& input, const std::string& reason);
  void onNotice(const std::string& input, const std::string& text);
  /*! Once a second: the camera_info watchdog and the diagnostics. */
  void onTimer();
  void checkCameraInfo();
  void produceDiagnostics(diagnostic_updater::DiagnosticStatusWrapper& status);
  void addLatencyDiagnostics(diagnostic_updater::DiagnosticStatusWrapper& status);

  ros::NodeHandle nh_;
  ros::NodeHandle private_nh_;
  std::string name_;

  PipelineOptions pipeline_options_;
  OutputOptions output_options_;
  std::shared_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf_broadcaster_;
  std::unique_ptr<EstimatorPipeline> pipeline_;

  // Image and camera_info are synchronised here rather than by image_transport's
  // CameraSubscriber so that each side can be counted: "images but no camera_info" is detectable.
  std::unique_ptr<image_transport::ImageTransport> image_transport_;
  std::unique_ptr<image_transport::ImageTransport> private_image_transport_;
  image_transport::SubscriberFilter image_filter_;
  message_filters::Subscriber<sensor_msgs::CameraInfo> info_filter_;
  std::unique_ptr<message_filters::TimeSynchronizer<sensor_msgs::Image, sensor_msgs::CameraInfo>>
      camera_sync_;
  ros::Subscriber imu_sub_, range_sub_, magnetometer_sub_, initial_pose_sub_;

  ros::Publisher pose_pub_, odom_pub_, particles_pub_, detections_pub_, status_pub_, markers_pub_, guidance_pub_;
  image_transport::Publisher debug_image_pub_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  std::unique_ptr<InputDiagnostics> input_diagnostics_;
  std::unique_ptr<EstimatorReconfigure> reconfigure_;
  unsigned long reconfigurations_ = 0, rejected_reconfigurations_ = 0;
  /*! Per published frame over the last second: image stamp to ~pose, callback entry to ~pose. */
  LatencyWindow stamp_latencies_{1.0, 1000}, callback_latencies_{1.0, 1000};
  FrameLatency last_latency_;
  ros::WallTimer timer_;

  /*! Messages received per input since start, and at the last diagnostics update (for rates). */
  std::map<std::string, unsigned long> received_, received_at_last_report_;
  ros::WallTime last_report_time_;
  /*! The camera_info watchdog: images and camera_info seen since the last synchronised pair. */
  unsigned long images_since_pair_ = 0, infos_since_pair_ = 0;
  ros::WallTime last_pair_time_;
  bool camera_info_missing_ = false;

  std::map<std::string, std::string> topic_of_input_;
  std::map<std::string, ros::WallTime> last_warning_;
  ros::Time last_particles_stamp_;
  FrameResult last_result_;
  bool has_result_ = false;

  std::unique_ptr<ExposureController> exposure_controller_;  // null: exposure/enabled false
  SaturationAnalyzer saturation_analyzer_;
  unsigned long exposure_time_jump_resets_ = 0;
  ros::Publisher exposure_pub_;
};

}  // namespace beacon_landing
