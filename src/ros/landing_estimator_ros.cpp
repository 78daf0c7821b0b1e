#include "beacon_landing/ros/landing_estimator_ros.hpp"

#include <cv_bridge/cv_bridge.h>
#include <image_transport/camera_common.h>
#include <nodelet/nodelet.h>  // the NODELET_* logging macros (they call getName())
#include <std_msgs/Float64.h>
#include <tf2_eigen/tf2_eigen.h>

#include "beacon_landing/params/config_loader.hpp"
#include "beacon_landing/ros/message_adapters.hpp"
#include "beacon_landing/ros/node_handle_parameter_reader.hpp"

namespace beacon_landing {

namespace {

// One warning per input (or watchdog) in this period; diagnostics carry the full counts.
constexpr double kWarningPeriodS = 5.0;
constexpr uint32_t kImageQueue = 2;
constexpr uint32_t kCameraSyncQueue = 5;
constexpr uint32_t kImuQueue = 200;
constexpr uint32_t kRangeQueue = 20;
constexpr uint32_t kMagnetometerQueue = 50;
const char* const kInputs[] = {"image", "camera_info", "imu", "altimeter", "magnetometer", "initialpose"};

}  // namespace

LandingEstimatorRos::LandingEstimatorRos(const ros::NodeHandle& nh, const ros::NodeHandle& private_nh,
                                         std::string name)
    : nh_(nh), private_nh_(private_nh), name_(std::move(name)) {}

LandingEstimatorRos::~LandingEstimatorRos() = default;

bool LandingEstimatorRos::start() {
  const NodeHandleParameterReader reader(private_nh_);
  EstimatorConfig config;
  ExposureConfig exposure_config;
  std::string error;
  if (!loadEstimatorConfig(reader, &config, &error) ||
      !loadPipelineOptions(reader, &pipeline_options_, &error) ||
      !loadOutputOptions(reader, pipeline_options_, &output_options_, &error) ||
      !loadExposureConfig(reader, &exposure_config, &error)) {
    NODELET_FATAL("%s. The landing estimator does not start.", error.c_str());
    return false;
  }

  tf_buffer_ = std::make_shared<tf2_ros::Buffer>();
  tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_);
  tf_broadcaster_ = std::make_unique<tf2_ros::TransformBroadcaster>();
  pipeline_ = std::make_unique<EstimatorPipeline>(
      config, pipeline_options_, tf_buffer_,
      [this](const std::string& input, const std::string& reason) { onRejection(input, reason); });
  pipeline_->setNoticeHandler(
      [this](const std::string& input, const std::string& text) { onNotice(input, text); });
  pipeline_->setTimeJumpHandler([this] { tf_buffer_->clear(); });

  pose_pub_ = private_nh_.advertise<geometry_msgs::PoseWithCovarianceStamped>("pose", 1, true);
  odom_pub_ = private_nh_.advertise<nav_msgs::Odometry>("odom", 10);
  particles_pub_ = private_nh_.advertise<geometry_msgs::PoseArray>("particles", 1);
  detections_pub_ = private_nh_.advertise<BeaconDetections>("detections", 10);
  status_pub_ = private_nh_.advertise<EstimatorStatus>("status", 10);
  guidance_pub_ = private_nh_.advertise<ApproachGuidance>("guidance", 10);
  markers_pub_ = private_nh_.advertise<visualization_msgs::MarkerArray>("runway_markers", 1, true);
  markers_pub_.publish(runwayMarkers(config.runway, pipeline_options_.runway_frame));
  private_image_transport_ = std::make_unique<image_transport::ImageTransport>(private_nh_);
  debug_image_pub_ = private_image_transport_->advertise("debug_image", 1);
  if (exposure_config.enabled) {
    exposure_controller_ = std::make_unique<ExposureController>(exposure_config);
    exposure_pub_ = private_nh_.advertise<std_msgs::Float64>("exposure_command", 1, true);
  }

  diagnostics_ = std::make_unique<diagnostic_updater::Updater>(nh_, private_nh_, name_);
  diagnostics_->setHardwareID(output_options_.diagnostics.hardware_id);
  diagnostics_->add("landing estimator", this, &LandingEstimatorRos::produceDiagnostics);
  input_diagnostics_ = std::make_unique<InputDiagnostics>(diagnostics_.get(), output_options_.diagnostics);
  image_transport_ = std::make_unique<image_transport::ImageTransport>(nh_);
  // No Nagle delay on the inputs a frame waits for: a message goes out as soon as it is written.
  const ros::TransportHints low_latency = ros::TransportHints().tcpNoDelay();
  const image_transport::TransportHints hints("raw", low_latency, private_nh_);
  image_filter_.subscribe(*image_transport_, "camera/image_raw", kImageQueue, hints);
  // Same naming rule as CameraSubscriber: camera_info is the image topic's sibling.
  info_filter_.subscribe(nh_, image_transport::getCameraInfoTopic(nh_.resolveName("camera/image_raw")),
                         kImageQueue, low_latency);
  camera_sync_ =
      std::make_unique<message_filters::TimeSynchronizer<sensor_msgs::Image, sensor_msgs::CameraInfo>>(
          image_filter_, info_filter_, kCameraSyncQueue);
  // After a jump back in sim time (a looping bag) stale half pairs of the old loop would hold the
  // queue and push out every new pair: clear it, as tf2_ros does with its buffer.
  camera_sync_->setReset(true);
  camera_sync_->registerCallback(
      boost::bind(&LandingEstimatorRos::onCamera, this, boost::placeholders::_1, boost::placeholders::_2));
  image_filter_.registerCallback(
      boost::function<void(const sensor_msgs::ImageConstPtr&)>([this](const sensor_msgs::ImageConstPtr& image) {
        ++received_["image"];
        ++images_since_pair_;
        input_diagnostics_->tick(InputDiagnostics::Input::kCamera, image->header.stamp);
      }));
  info_filter_.registerCallback(boost::function<void(const sensor_msgs::CameraInfoConstPtr&)>(
      [this](const sensor_msgs::CameraInfoConstPtr&) {
        ++received_["camera_info"];
        ++infos_since_pair_;
      }));
  imu_sub_ = nh_.subscribe("imu/data", kImuQueue, &LandingEstimatorRos::onImu, this, low_latency);
  range_sub_ = nh_.subscribe("altimeter", kRangeQueue, &LandingEstimatorRos::onRange, this);
  magnetometer_sub_ =
      nh_.subscribe("magnetometer", kMagnetometerQueue, &LandingEstimatorRos::onMagneticField, this);
  initial_pose_sub_ = nh_.subscribe("initialpose", 1, &LandingEstimatorRos::onInitialPose, this);
  topic_of_input_ = {{"image", image_filter_.getTopic()},
                     {"camera_info", info_filter_.getTopic()},
                     {"imu", imu_sub_.getTopic()},
                     {"altimeter", range_sub_.getTopic()},
                     {"magnetometer", magnetometer_sub_.getTopic()},
                     {"initialpose", initial_pose_sub_.getTopic()}};

  reconfigure_ = std::make_unique<EstimatorReconfigure>(
      private_nh_, config,
      [this](const EstimatorConfig& requested, std::string* problem) {
        return pipeline_->estimator().reconfigure(requested, problem);
      },
      [this](const std::string& problem) {
        if (problem.empty()) {
          ++reconfigurations_;
          NODELET_INFO("dynamic_reconfigure: new tunables take effect from the next frame");
        } else {
          ++rejected_reconfigurations_;
          NODELET_WARN("dynamic_reconfigure: request refused, the running values stay: %s", problem.c_str());
        }
      });

  last_report_time_ = last_pair_time_ = ros::WallTime::now();
  timer_ = nh_.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { onTimer(); });

  NODELET_INFO("Landing estimator started: %d particles, %zu beacons, images on %s, pose on %s",
               config.filter.particle_count, config.runway.beacons.size(), image_filter_.getTopic().c_str(),
               pose_pub_.getTopic().c_str());
  return true;
}

void LandingEstimatorRos::onCamera(const sensor_msgs::ImageConstPtr& image,
                                   const sensor_msgs::CameraInfoConstPtr& info) {
  const SteadyClock::time_point entry = SteadyClock::now();
  images_since_pair_ = infos_since_pair_ = 0;
  last_pair_time_ = ros::WallTime::now();
  FrameResult result;
  if (!pipeline_->onImage(*image, *info, &result)) return;
  last_result_ = result;
  has_result_ = true;
  publishFrame(*image, result, entry);
  publishDebugImage(image, result);
  publishExposure(result);
}

void LandingEstimatorRos::publishExposure(const FrameResult& result) {
  if (!exposure_controller_) return;
  // A looping bag resets the estimator to its prior; the exposure starts over with it.
  if (pipeline_->timeJumpResets() != exposure_time_jump_resets_) {
    exposure_time_jump_resets_ = pipeline_->timeJumpResets();
    exposure_controller_->reset();
  }
  const LandingEstimator& estimator = pipeline_->estimator();
  // The frame the pipeline just estimated from: no second conversion of the image.
  const ExposureObservation observation = saturation_analyzer_.analyze(
      pipeline_->lastFrame(), estimator.lastDetections(), estimator.config().detector.significant_bits);
  std_msgs::Float64 command;
  command.data = exposure_controller_->update(observation, &result);
  exposure_pub_.publish(command);
}

void LandingEstimatorRos::onImu(const sensor_msgs::ImuConstPtr& msg) {
  ++received_["imu"];
  input_diagnostics_->tick(InputDiagnostics::Input::kImu, msg->header.stamp);
  pipeline_->onImu(*msg);
}

void LandingEstimatorRos::onRange(const sensor_msgs::RangeConstPtr& msg) {
  ++received_["altimeter"];
  input_diagnostics_->tick(InputDiagnostics::Input::kAltimeter, msg->header.stamp);
  pipeline_->onRange(*msg);
}

void LandingEstimatorRos::onMagneticField(const sensor_msgs::MagneticFieldConstPtr& msg) {
  ++received_["magnetometer"];
  input_diagnostics_->tick(InputDiagnostics::Input::kMagnetometer, msg->header.stamp);
  pipeline_->onMagneticField(*msg);
}

void LandingEstimatorRos::onInitialPose(const geometry_msgs::PoseWithCovarianceStampedConstPtr& msg) {
  ++received_["initialpose"];
  pipeline_->onInitialPose(*msg);
}

void LandingEstimatorRos::publishFrame(const sensor_msgs::Image& image, const FrameResult& result,
                                       SteadyClock::time_point callback_entry) {
  std_msgs::Header header;
  header.stamp = image.header.stamp;
  header.frame_id = pipeline_options_.runway_frame;
  pose_pub_.publish(toPoseMessage(result, header));
  FrameLatency latency;
  latency.stamp_ms = (ros::Time::now() - image.header.stamp).toSec() * 1e3;
  latency.callback_ms = std::chrono::duration<double, std::milli>(SteadyClock::now() - callback_entry).count();
  const double wall_now = ros::WallTime::now().toSec();
  stamp_latencies_.add(wall_now, latency.stamp_ms);
  callback_latencies_.add(wall_now, latency.callback_ms);
  last_latency_ = latency;

  Eigen::Vector3d body_rate = Eigen::Vector3d::Zero();
  Eigen::Matrix3d body_rate_covariance = Eigen::Matrix3d::Zero();
  pipeline_->lastBodyRate(&body_rate, &body_rate_covariance);
  odom_pub_.publish(
      toOdometryMessage(result, header, pipeline_options_.base_frame, body_rate, body_rate_covariance));
  publishTransform(header, result);
  publishParticles(header);
  const LandingEstimator& estimator = pipeline_->estimator();
  detections_pub_.publish(toDetectionsMessage(estimator.lastDetections(), image.header));
  status_pub_.publish(toStatusMessage(result, header, estimator.config().filter.particle_count,
                                      estimator.lastDetections().size(), latency));
  guidance_pub_.publish(toGuidanceMessage(result, output_options_.guidance, header));
}

void LandingEstimatorRos::publishTransform(const std_msgs::Header& header, const FrameResult& result) {
  if (!output_options_.publish_tf) return;
  const Eigen::Isometry3d runway_to_base = runwayToBase(result.pose);
  if (output_options_.odom_frame.empty()) {
    geometry_msgs::TransformStamped transform = tf2::eigenToTransform(runway_to_base);
    transform.header = header;
    transform.child_frame_id = pipeline_options_.base_frame;
    tf_broadcaster_->sendTransform(transform);
    return;
  }
  // As amcl does for map -> odom: keep odom -> base continuous and correct it from above.
  Eigen::Isometry3d odom_to_base;
  try {
    odom_to_base = tf2::transformToEigen(
        tf_buffer_->lookupTransform(output_options_.odom_frame, pipeline_options_.base_frame, header.stamp));
  } catch (const tf2::TransformException& e) {
    onRejection("tf", "no " + output_options_.odom_frame + " -> " + pipeline_options_.base_frame +
                          " at the image stamp, runway -> odom not published: " + e.what());
    return;
  }
  geometry_msgs::TransformStamped transform = tf2::eigenToTransform(runway_to_base * odom_to_base.inverse());
  transform.header = header;
  transform.header.stamp += ros::Duration(output_options_.transform_tolerance_s);
  transform.child_frame_id = output_options_.odom_frame;
  tf_broadcaster_->sendTransform(transform);
}

void LandingEstimatorRos::publishParticles(const std_msgs::Header& header) {
  if (particles_pub_.getNumSubscribers() == 0) return;
  const double rate = output_options_.particles_rate_hz;
  if (rate > 0.0 && !last_particles_stamp_.isZero() && header.stamp >= last_particles_stamp_ &&
      (header.stamp - last_particles_stamp_).toSec() < 1.0 / rate) {
    return;
  }
  last_particles_stamp_ = header.stamp;
  std::vector<Eigen::Vector3d> positions;
  std::vector<double> yaws;
  pipeline_->estimator().particlePoses(&positions, &yaws);
  particles_pub_.publish(toParticlesMessage(positions, yaws, header));
}

void LandingEstimatorRos::publishDebugImage(const sensor_msgs::ImageConstPtr& image,
                                            const FrameResult& result) {
  if (debug_image_pub_.getNumSubscribers() == 0) return;
  try {
    const cv_bridge::CvImageConstPtr display =
        cv_bridge::cvtColorForDisplay(cv_bridge::toCvShare(image), sensor_msgs::image_encodings::BGR8);
    cv_bridge::CvImage canvas(image->header, sensor_msgs::image_encodings::BGR8, display->image.clone());
    drawDebugOverlay(pipeline_->estimator(), result, &canvas.image);
    debug_image_pub_.publish(canvas.toImageMsg());
  } catch (const std::exception& e) {  // cv_bridge::Exception and cv::Exception alike
    onRejection("debug_image", std::string("could not draw the debug image: ") + e.what());
  }
}

void LandingEstimatorRos::onRejection(const std::string& input, const std::string& reason) {
  const ros::WallTime now = ros::WallTime::now();
  ros::WallTime& last = last_warning_[input];
  if (!last.isZero() && (now - last).toSec() < kWarningPeriodS) return;
  last = now;
  const auto topic = topic_of_input_.find(input);
  const std::string where = topic == topic_of_input_.end() ? input : input + " on " + topic->second;
  NODELET_WARN("%s: %s", where.c_str(), reason.c_str());
}

void LandingEstimatorRos::onNotice(const std::string& input, const std::string& text) {
  NODELET_WARN("%s: %s", input.c_str(), text.c_str());
}

void LandingEstimatorRos::onTimer() {
  checkCameraInfo();
  diagnostics_->update();
}

void LandingEstimatorRos::checkCameraInfo() {
  const double waited = (ros::WallTime::now() - last_pair_time_).toSec();
  camera_info_missing_ = images_since_pair_ > 0 && waited > output_options_.camera_info_warn_s;
  if (!camera_info_missing_) return;
  const std::string& image_topic = topic_of_input_["image"];
  const std::string& info_topic = topic_of_input_["camera_info"];
  if (infos_since_pair_ == 0) {
    onRejection("camera_watchdog", "images arrive on " + image_topic + " but no camera_info on " +
                                       info_topic + " for " + std::to_string(static_cast<int>(waited)) +
                                       " s: frames are not processed");
  } else {
    onRejection("camera_watchdog", "images on " + image_topic + " and camera_info on " + info_topic +
                                       " arrive but never with the same stamp: frames are not processed");
  }
}

void LandingEstimatorRos::produceDiagnostics(diagnostic_updater::DiagnosticStatusWrapper& status) {
  const EstimatorState state = pipeline_->estimator().state();
  const DiagnosticsOptions& limits = output_options_.diagnostics;
  const double position_sigma =
      has_result_ ? std::sqrt(last_result_.pose.covariance.topLeftCorner<3, 3>().trace()) : 0.0;
  using diagnostic_msgs::DiagnosticStatus;
  status.summary(DiagnosticStatus::OK, toString(state));
  if (state != EstimatorState::kTracking) status.mergeSummary(DiagnosticStatus::WARN, toString(state));
  if (camera_info_missing_) status.mergeSummary(DiagnosticStatus::WARN, "images without camera_info");
  if (has_result_ && position_sigma > limits.position_sigma_error_m) {
    status.mergeSummary(DiagnosticStatus::ERROR, "position sigma above position_sigma_error_m");
  } else if (has_result_ && position_sigma > limits.position_sigma_warn_m) {
    status.mergeSummary(DiagnosticStatus::WARN, "position sigma above position_sigma_warn_m");
  }
  if (has_result_ && state == EstimatorState::kTracking && !last_result_.integrity.integrity_ok) {
    status.mergeSummaryf(DiagnosticStatus::WARN, "integrity lost (%s)", toString(last_result_.integrity.verdict));
  }
  status.add("state", toString(state));

  const ros::WallTime now = ros::WallTime::now();
  const double elapsed = std::max((now - last_report_time_).toSec(), 1e-3);
  for (const char* input : kInputs) {
    const unsigned long count = received_[input];
    status.addf(std::string("rate ") + input + " (Hz)", "%.1f",
                static_cast<double>(count - received_at_last_report_[input]) / elapsed);
  }
  received_at_last_report_ = received_;
  last_report_time_ = now;
  addLatencyDiagnostics(status);

  const RejectionCounters& rejections = pipeline_->rejections();
  status.add("rejected messages", rejections.total);
  for (const auto& entry : rejections.by_reason) status.add("rejected " + entry.first, entry.second);
  for (const auto& entry : rejections.ignored_by_reason) status.add("ignored " + entry.first, entry.second);
  status.add("time-jump resets", pipeline_->timeJumpResets());
  status.add("reconfigurations applied", reconfigurations_);
  status.add("reconfigurations refused", rejected_reconfigurations_);
  if (has_result_) {
    status.add("matched beacons", last_result_.matched_beacons);
    status.add("visible beacons", last_result_.visible_beacons);
    status.addf("position sigma (m)", "%.2f", position_sigma);
    status.addf("position sigma warn/error (m)", "%.1f / %.1f", limits.position_sigma_warn_m,
                limits.position_sigma_error_m);
    const IntegrityResult& integrity = last_result_.integrity;
    status.add("integrity", toString(integrity.verdict));
    status.addf("horizontal protection level (m)", "%.2f", integrity.horizontal_protection_level_m);
    status.addf("vertical protection level (m)", "%.2f", integrity.vertical_protection_level_m);
  }
}

void LandingEstimatorRos::addLatencyDiagnostics(diagnostic_updater::DiagnosticStatusWrapper& status) {
  const double now = ros::WallTime::now().toSec();
  double stamp_median = 0.0, callback_median = 0.0;
  size_t frames = 0;
  if (!stamp_latencies_.median(now, &stamp_median, &frames) ||
      !callback_latencies_.median(now, &callback_median, &frames)) {
    status.add("frames published in the last second", 0);
    return;
  }
  status.add("frames published in the last second", frames);
  status.addf("latency image stamp to pose, median last second (ms)", "%.2f", stamp_median);
  status.addf("latency callback to pose, median last second (ms)", "%.2f", callback_median);
}

}  // namespace beacon_landing
