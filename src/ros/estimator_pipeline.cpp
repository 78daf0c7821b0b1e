#include "beacon_landing/ros/estimator_pipeline.hpp"

#include <tf2/exceptions.h>
#include <tf2_eigen/tf2_eigen.h>

#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <sstream>

#include "beacon_landing/ros/message_adapters.hpp"

namespace beacon_landing {

namespace {

// How long (message time) after a jump back late messages of the old time line are expected.
constexpr double kStragglerWindowS = 5.0;

std::string seconds(double value) {
  std::ostringstream text;
  text.precision(3);
  text << std::fixed << value << " s";
  return text.str();
}

}  // namespace

class EstimatorPipeline::Impl {
 public:
  Impl(const EstimatorConfig& config, const PipelineOptions& options,
       std::shared_ptr<const tf2::BufferCore> tf, RejectionHandler on_reject)
      : options_(options), tf_(std::move(tf)), on_reject_(std::move(on_reject)), estimator_(config) {}

  void onImu(const sensor_msgs::Imu& msg) {
    guarded("imu", [&] {
      if (!admitStamp("imu", msg.header.stamp)) return;
      Eigen::Isometry3d base_to_imu;
      if (!lookupExtrinsics("imu", msg.header, &base_to_imu)) return;
      ImuSample sample;
      Eigen::Matrix3d rate_covariance;
      const AdapterVerdict verdict =
          imuToSample(msg, Eigen::Quaterniond(base_to_imu.linear()), &sample, &rate_covariance);
      if (!record("imu", verdict) || !recordCore("imu", estimator_.addImu(sample), sample.stamp)) return;
      newest_imu_stamp_ = sample.stamp;
      body_rate_ = sample.angular_velocity_base;
      body_rate_covariance_ = rate_covariance;
      has_body_rate_ = true;
    });
  }

  void onRange(const sensor_msgs::Range& msg) {
    guarded("altimeter", [&] {
      if (!admitStamp("altimeter", msg.header.stamp)) return;
      Eigen::Isometry3d base_to_sensor;
      if (!lookupExtrinsics("altimeter", msg.header, &base_to_sensor)) return;
      RangeSample sample;
      if (!record("altimeter", rangeToSample(msg, base_to_sensor, &sample))) return;
      recordCore("altimeter", estimator_.addRange(sample), sample.stamp);
    });
  }

  void onMagneticField(const sensor_msgs::MagneticField& msg) {
    guarded("magnetometer", [&] {
      if (!admitStamp("magnetometer", msg.header.stamp)) return;
      Eigen::Isometry3d base_to_sensor;
      if (!lookupExtrinsics("magnetometer", msg.header, &base_to_sensor)) return;
      MagneticSample sample;
      const Eigen::Quaterniond rotation(base_to_sensor.linear());
      if (!record("magnetometer", magneticFieldToSample(msg, rotation, &sample))) return;
      recordCore("magnetometer", estimator_.addMagneticField(sample), sample.stamp);
    });
  }

  void onInitialPose(const geometry_msgs::PoseWithCovarianceStamped& msg) {
    guarded("initialpose", [&] {
      ReseedRequest request;
      if (!record("initialpose", initialPoseToReseed(msg, options_.runway_frame, &request))) return;
      estimator_.reseed(request.position, request.yaw_rad, request.sigma);
      notice("initialpose", "re-seeded around the given pose");
    });
  }

  bool onImage(const sensor_msgs::Image& image, const sensor_msgs::CameraInfo& info, FrameResult* result) {
    bool processed = false;
    guarded("image", [&] {
      if (!admitStamp("image", image.header.stamp) || !updateCamera(info, image.header.stamp.toSec())) {
        return;
      }
      GreyImageView view;
      if (!record("image", greyViewFromImage(image, static_cast<int>(info.width),
                                             static_cast<int>(info.height), &grey_buffer_, &view))) {
        return;
      }
      if (newest_imu_stamp_ <= 0.0) {
        if (inStartGrace(view.stamp)) {
          ++counters_.ignored_by_reason["image: before the first IMU sample"];
        } else {
          reject("image", "no IMU sample yet (the estimator needs the IMU's roll and pitch)");
        }
        return;
      }
      // Ahead of every other input, not only the IMU: a silent IMU is coasted through (then
      // LOST), a frame from the future is a clock problem.
      const double ahead = view.stamp - newest_stamp_;
      if (ahead > options_.max_future_s) {
        reject("image", "stamped far ahead of the other inputs", seconds(ahead));
        return;
      }
      processed = recordCore("image", estimator_.processImage(view, result), view.stamp);
      if (processed) {
        last_frame_ = view;
        reportDegradedFrame(*result);
      }
    });
    return processed;
  }

  /*! A frame the estimator had to coast through is counted and reported like a rejection:
   *  the IMU has gone silent, or none of the beacons that should be in view was found (the sun,
   *  a dark or a cluttered frame). */
  void reportDegradedFrame(const FrameResult& result) {
    const double imu_gap = result.stamp - newest_imu_stamp_;
    if (newest_imu_stamp_ > 0.0 && imu_gap > estimator_.config().filter.imu_timeout_s) {
      reject("imu", "silent for longer than filter/imu_timeout_s: coasting, then LOST", seconds(imu_gap));
    }
    if (result.state == EstimatorState::kTracking && result.visible_beacons > 0 && result.matched_beacons == 0) {
      reject("image", "none of the beacons in view found (blinded, dark or cluttered frame)",
             std::to_string(result.visible_beacons) + " expected, " +
                 std::to_string(estimator_.lastDetections().size()) + " lights detected");
    }
  }

  bool lastBodyRate(Eigen::Vector3d* rate, Eigen::Matrix3d* covariance) const {
    if (!has_body_rate_) return false;
    *rate = body_rate_;
    *covariance = body_rate_covariance_;
    return true;
  }

  void setNoticeHandler(RejectionHandler on_notice) { on_notice_ = std::move(on_notice); }
  void setTimeJumpHandler(std::function<void()> on_time_jump) { on_time_jump_ = std::move(on_time_jump); }
  const GreyImageView& lastFrame() const { return last_frame_; }
  unsigned long timeJumpResets() const { return time_jump_resets_; }
  const RejectionCounters& rejections() const { return counters_; }
  LandingEstimator& estimator() { return estimator_; }
  const PipelineOptions& options() const { return options_; }

 private:
  /*! Runs one message's handling; any exception becomes a rejection (nothing may escape into the
   *  nodelet manager's callback thread). */
  template <typename Handling>
  void guarded(const std::string& input, Handling handling) {
    try {
      handling();
    } catch (const std::exception& e) {
      reject(input, "internal error", e.what());
    }
  }

  void reject(const std::string& input, const std::string& reason, const std::string& detail = {}) {
    ++counters_.by_reason[input + ": " + reason];
    ++counters_.total;
    if (on_reject_) on_reject_(input, detail.empty() ? reason : reason + " (" + detail + ")");
  }

  void notice(const std::string& input, const std::string& text) {
    if (on_notice_) on_notice_(input, text);
  }

  /*! Counts an adapter's verdict; true when the message may go on. */
  bool record(const std::string& input, const AdapterVerdict& verdict) {
    switch (verdict.kind) {
      case AdapterVerdict::Kind::kAccepted:
        return true;
      case AdapterVerdict::Kind::kIgnored:
        ++counters_.ignored_by_reason[input + ": " + verdict.reason];
        return false;
      case AdapterVerdict::Kind::kRejected:
        reject(input, verdict.reason, verdict.detail);
        return false;
    }
    return false;
  }

  /*! Counts the core's verdict; an accepted input advances the newest stamps. */
  bool recordCore(const std::string& input, InputVerdict verdict, double stamp) {
    if (verdict != InputVerdict::kAccepted) {
      reject(input, verdict == InputVerdict::kStale ? "out-of-order or duplicate stamp" : toString(verdict));
      return false;
    }
    newest_stamp_ = std::max(newest_stamp_, stamp);
    double& own = newest_by_input_[input];
    own = std::max(own, stamp);
    return true;
  }

  /*! Rejects unset stamps; a stamp far behind the input's own newest one (a looping bag, a
   *  restarted simulator) resets the estimator instead of being dropped as stale. Compared per
   *  input, so that one subscription whose queue lags behind the others under load is no jump
   *  (the image's lead over the others has its own check). Messages of the old time
   *  line still queued in other subscriptions arrive just after the jump; they are ignored, not
   *  taken as a jump forward and then back again (one jump, one reset). */
  bool admitStamp(const std::string& input, const ros::Time& stamp_time) {
    if (stamp_time.isZero()) {
      reject(input, "header.stamp is zero");
      return false;
    }
    const double stamp = stamp_time.toSec();
    if (isFromBeforeTheJump(stamp)) {
      ++counters_.ignored_by_reason[input + ": sent before the last time jump"];
      return false;
    }
    if (time_line_start_ <= 0.0) time_line_start_ = stamp;
    const auto own = newest_by_input_.find(input);
    const double back = own == newest_by_input_.end() ? 0.0 : own->second - stamp;
    if (back > options_.time_jump_s) {
      estimator_.reset();
      ++time_jump_resets_;
      jumped_from_ = newest_stamp_;
      jumped_to_ = stamp;
      time_line_start_ = stamp;
      newest_stamp_ = stamp;
      newest_by_input_.clear();
      newest_imu_stamp_ = 0.0;
      camera_tf_missing_since_ = 0.0;
      has_body_rate_ = false;
      notice(input, "time jumped back by " + seconds(back) + ": estimator reset");
      if (on_time_jump_) on_time_jump_();
    }
    return true;
  }

  /*! The first camera_tf_wait_s (message time) after the start or a reset: inputs may come
   *  before tf or the IMU do, which is no fault yet. */
  bool inStartGrace(double stamp) const { return stamp - time_line_start_ < options_.camera_tf_wait_s; }

  /*! Within kStragglerWindowS of message time after a jump back: a stamp of the old time line,
   *  far ahead of the new one but not past where the old one ended. */
  bool isFromBeforeTheJump(double stamp) {
    if (jumped_from_ <= 0.0) return false;
    if (newest_stamp_ - jumped_to_ > kStragglerWindowS) {
      jumped_from_ = 0.0;
      return false;
    }
    return stamp - newest_stamp_ > options_.time_jump_s && stamp <= jumped_from_;
  }

  /*! Pose of the message's frame in the base frame from tf (latest: extrinsics are static).
   *  Right after start tf may not have them yet: ignored (counted) in the start grace, then
   *  rejected. */
  bool lookupExtrinsics(const std::string& input, const std_msgs::Header& header, Eigen::Isometry3d* base_to_frame) {
    std::string error;
    if (tryLookup(header.frame_id, base_to_frame, &error)) return true;
    if (inStartGrace(header.stamp.toSec())) {
      ++counters_.ignored_by_reason[input + ": waiting for tf at start"];
      return false;
    }
    reject(input, "no extrinsics from tf", error);
    return false;
  }

  /*! tf's transform, else the last one tf gave for the frame: a tf buffer cleared on a time jump
   *  has lost /tf_static until it is sent again, but the sensors have not moved. */
  bool tryLookup(const std::string& frame_id, Eigen::Isometry3d* base_to_frame, std::string* error) {
    const std::string frame = normalizedFrameId(frame_id);
    if (frame.empty()) {
      *error = "empty header.frame_id";
      return false;
    }
    if (frame == options_.base_frame) {
      *base_to_frame = Eigen::Isometry3d::Identity();
      return true;
    }
    try {
      *base_to_frame = tf2::transformToEigen(tf_->lookupTransform(options_.base_frame, frame, ros::Time(0)));
      known_extrinsics_[frame] = *base_to_frame;
      return true;
    } catch (const tf2::TransformException& e) {
      const auto known = known_extrinsics_.find(frame);
      if (known != known_extrinsics_.end()) {
        *base_to_frame = known->second;
        return true;
      }
      *error = options_.base_frame + " -> " + frame + ": " + e.what();
      return false;
    }
  }

  /*! Keeps the estimator's camera in step with camera_info and the extrinsics; the model is
   *  rebuilt only when one of them changes. */
  bool updateCamera(const sensor_msgs::CameraInfo& info, double stamp) {
    if (!has_info_ || !sameCalibration(info, last_info_)) {
      last_info_ = info;
      has_info_ = true;
      info_verdict_ = cameraModelFromInfo(info, &camera_);
      camera_changed_ = true;
    }
    if (!record("camera_info", info_verdict_)) return false;

    Eigen::Isometry3d base_to_camera;
    if (!cameraExtrinsics(info.header.frame_id, stamp, &base_to_camera)) return false;
    if (camera_changed_ || !estimator_.hasCamera() ||
        !base_to_camera.isApprox(estimator_.baseToCamera(), 1e-12)) {
      std::string error;
      if (!estimator_.setCamera(camera_, base_to_camera, &error)) {
        reject("camera_info", "camera unusable with the estimator's parameters", error);
        return false;
      }
      camera_changed_ = false;
    }
    return true;
  }

  /*! tf first; while it is missing wait camera_tf_wait_s (stamp time), then the fallback. */
  bool cameraExtrinsics(const std::string& frame_id, double stamp, Eigen::Isometry3d* base_to_camera) {
    std::string error;
    if (tryLookup(frame_id, base_to_camera, &error)) {
      camera_tf_missing_since_ = 0.0;
      return true;
    }
    if (camera_tf_missing_since_ <= 0.0) camera_tf_missing_since_ = stamp;
    if (stamp - camera_tf_missing_since_ < options_.camera_tf_wait_s) {
      reject("image", "waiting for the camera's tf", error);
      return false;
    }
    if (!options_.has_camera_fallback) {
      reject("image", "no camera extrinsics from tf and no camera_fallback parameters", error);
      return false;
    }
    if (!fallback_announced_) {
      notice("image", "no tf for the camera (" + error + "); using camera_fallback/xyz and rpy_deg");
      fallback_announced_ = true;
    }
    *base_to_camera = options_.camera_fallback;
    return true;
  }

  PipelineOptions options_;
  std::shared_ptr<const tf2::BufferCore> tf_;
  RejectionHandler on_reject_;
  RejectionHandler on_notice_;
  std::function<void()> on_time_jump_;
  LandingEstimator estimator_;
  RejectionCounters counters_;
  unsigned long time_jump_resets_ = 0;

  // Stamps in seconds; zero means "none yet" (zero stamps are rejected on entry).
  double newest_stamp_ = 0.0;  // of any input
  std::map<std::string, double> newest_by_input_;
  double jumped_from_ = 0.0;  // the newest stamp before the last jump back, while stragglers may come
  double jumped_to_ = 0.0;
  double newest_imu_stamp_ = 0.0;
  double camera_tf_missing_since_ = 0.0;
  double time_line_start_ = 0.0;  // the first stamp, or the one that reset the estimator
  bool fallback_announced_ = false;
  std::map<std::string, Eigen::Isometry3d> known_extrinsics_;

  sensor_msgs::CameraInfo last_info_;
  bool has_info_ = false;
  AdapterVerdict info_verdict_;
  CameraModel camera_;
  bool camera_changed_ = false;
  cv::Mat grey_buffer_;
  GreyImageView last_frame_;

  Eigen::Vector3d body_rate_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d body_rate_covariance_ = Eigen::Matrix3d::Zero();
  bool has_body_rate_ = false;
};

EstimatorPipeline::EstimatorPipeline(const EstimatorConfig& config, const PipelineOptions& options,
                                     std::shared_ptr<const tf2::BufferCore> tf, RejectionHandler on_reject)
    : impl_(std::make_shared<Impl>(config, options, std::move(tf), std::move(on_reject))) {}

void EstimatorPipeline::setNoticeHandler(RejectionHandler on_notice) {
  impl_->setNoticeHandler(std::move(on_notice));
}
void EstimatorPipeline::setTimeJumpHandler(std::function<void()> on_time_jump) {
  impl_->setTimeJumpHandler(std::move(on_time_jump));
}
void EstimatorPipeline::onImu(const sensor_msgs::Imu& msg) { impl_->onImu(msg); }
void EstimatorPipeline::onRange(const sensor_msgs::Range& msg) { impl_->onRange(msg); }
void EstimatorPipeline::onMagneticField(const sensor_msgs::MagneticField& msg) {
  impl_->onMagneticField(msg);
}
void EstimatorPipeline::onInitialPose(const geometry_msgs::PoseWithCovarianceStamped& msg) {
  impl_->onInitialPose(msg);
}
bool EstimatorPipeline::onImage(const sensor_msgs::Image& image, const sensor_msgs::CameraInfo& info,
                                FrameResult* result) {
  return impl_->onImage(image, info, result);
}
const GreyImageView& EstimatorPipeline::lastFrame() const { return impl_->lastFrame(); }
bool EstimatorPipeline::lastBodyRate(Eigen::Vector3d* rate, Eigen::Matrix3d* covariance) const {
  return impl_->lastBodyRate(rate, covariance);
}
unsigned long EstimatorPipeline::timeJumpResets() const { return impl_->timeJumpResets(); }
const RejectionCounters& EstimatorPipeline::rejections() const { return impl_->rejections(); }
const LandingEstimator& EstimatorPipeline::estimator() const { return impl_->estimator(); }
LandingEstimator& EstimatorPipeline::estimator() { return impl_->estimator(); }
const PipelineOptions& EstimatorPipeline::options() const { return impl_->options(); }

}  // namespace beacon_landing
