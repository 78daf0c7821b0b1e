#include "bag_replay.hpp"

#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/MagneticField.h>
#include <sensor_msgs/Range.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <map>
#include <queue>
#include <tuple>
#include <variant>

namespace beacon_landing {
namespace tools {
namespace {

using SensorMessage =
    std::variant<sensor_msgs::Imu::ConstPtr, sensor_msgs::Range::ConstPtr, sensor_msgs::MagneticField::ConstPtr,
                 sensor_msgs::Image::ConstPtr, sensor_msgs::CameraInfo::ConstPtr>;

struct QueuedMessage {
  ros::Time stamp;
  unsigned long sequence;  // keeps equal stamps in bag order
  SensorMessage message;
};

struct LaterFirst {
  bool operator()(const QueuedMessage& a, const QueuedMessage& b) const {
    return std::tie(a.stamp, a.sequence) > std::tie(b.stamp, b.sequence);
  }
};

/*! The images of one stamp and the latest camera_info with that stamp. */
struct PendingFrame {
  std::vector<sensor_msgs::Image::ConstPtr> images;
  sensor_msgs::CameraInfo::ConstPtr info;
};

/*! Re-sorts messages by header stamp within a window and hands them to the pipeline. */
class StampOrderedPlayer {
 public:
  StampOrderedPlayer(double reorder_window_s, EstimatorPipeline* pipeline, ReplayResult* result,
                     const FrameHook& on_frame)
      : reorder_window_(reorder_window_s), pipeline_(pipeline), result_(result), on_frame_(on_frame) {}

  /*! Queues a message read at \p bag_time and plays everything stamped a window before it. */
  void push(const ros::Time& stamp, SensorMessage message, const ros::Time& bag_time) {
    queue_.push(QueuedMessage{stamp, next_sequence_++, std::move(message)});
    const double horizon = bag_time.toSec() - reorder_window_;
    while (!queue_.empty() && queue_.top().stamp.toSec() <= horizon) playNext();
  }

  void finish() {
    while (!queue_.empty()) playNext();
    playFramesBefore(ros::TIME_MAX);
  }

 private:
  void playNext() {
    const QueuedMessage next = queue_.top();
    queue_.pop();
    noteStamp(next.stamp);
    // Every message of an image's stamp is in once the stream has moved past it.
    playFramesBefore(next.stamp);
    std::visit([&](const auto& message) { play(next.stamp, message); }, next.message);
  }

  void play(const ros::Time&, const sensor_msgs::Imu::ConstPtr& msg) { pipeline_->onImu(*msg); }
  void play(const ros::Time&, const sensor_msgs::Range::ConstPtr& msg) { pipeline_->onRange(*msg); }
  void play(const ros::Time&, const sensor_msgs::MagneticField::ConstPtr& msg) {
    pipeline_->onMagneticField(*msg);
  }
  void play(const ros::Time& stamp, const sensor_msgs::Image::ConstPtr& msg) {
    frames_[stamp].images.push_back(msg);
  }
  void play(const ros::Time& stamp, const sensor_msgs::CameraInfo::ConstPtr& msg) {
    frames_[stamp].info = msg;
  }

  void playFramesBefore(const ros::Time& stamp) {
    while (!frames_.empty() && frames_.begin()->first < stamp) {
      const PendingFrame& frame = frames_.begin()->second;
      for (const sensor_msgs::Image::ConstPtr& image : frame.images) {
        if (!frame.info) {
          ++result_->counts.images_without_info;
          continue;
        }
        eval::EstimateSample estimate;
        if (pipeline_->onImage(*image, *frame.info, &estimate.result)) {
          ++result_->counts.images_processed;
          if (on_frame_) on_frame_(*pipeline_, &estimate);
          result_->estimates.push_back(estimate);
        }
      }
      frames_.erase(frames_.begin());
    }
  }

  void noteStamp(const ros::Time& stamp) {
    if (stamp.isZero()) return;
    ReplayCounts& counts = result_->counts;
    const double seconds = stamp.toSec();
    if (counts.first_stamp == 0.0 || seconds < counts.first_stamp) counts.first_stamp = seconds;
    counts.last_stamp = std::max(counts.last_stamp, seconds);
  }

  const double reorder_window_;
  EstimatorPipeline* const pipeline_;
  ReplayResult* const result_;
  const FrameHook on_frame_;
  std::priority_queue<QueuedMessage, std::vector<QueuedMessage>, LaterFirst> queue_;
  unsigned long next_sequence_ = 0;
  std::map<ros::Time, PendingFrame> frames_;
};

/*! Instantiates \p instance as \p Message and queues it; counts it under \p count. */
template <typename Message>
void queueAs(const rosbag::MessageInstance& instance, unsigned long* count, ReplayCounts* counts,
             StampOrderedPlayer* player) {
  const boost::shared_ptr<Message> message = instance.instantiate<Message>();
  if (!message) {
    ++counts->messages_of_wrong_type;
    return;
  }
  ++*count;
  player->push(message->header.stamp, typename Message::ConstPtr(message), instance.getTime());
}

}  // namespace

std::shared_ptr<tf2::BufferCore> loadTransforms(const rosbag::Bag& bag, unsigned long* transform_count) {
  rosbag::View whole_bag(bag);
  const double duration_s = (whole_bag.getEndTime() - whole_bag.getBeginTime()).toSec();
  auto buffer = std::make_shared<tf2::BufferCore>(ros::Duration(std::max(10.0, duration_s + 1.0)));
  *transform_count = 0;
  rosbag::View tf_view(bag, rosbag::TopicQuery(std::vector<std::string>{"/tf_static", "/tf"}));
  for (const rosbag::MessageInstance& instance : tf_view) {
    const tf2_msgs::TFMessage::ConstPtr message = instance.instantiate<tf2_msgs::TFMessage>();
    if (!message) continue;
    const bool is_static = instance.getTopic() == "/tf_static";
    for (const geometry_msgs::TransformStamped& transform : message->transforms) {
      if (buffer->setTransform(transform, "bag", is_static)) ++*transform_count;
    }
  }
  return buffer;
}

ReplayResult replayBag(const rosbag::Bag& bag, const BagTopics& topics, double reorder_window_s,
                       EstimatorPipeline* pipeline, const FrameHook& on_frame) {
  ReplayResult result;
  ReplayCounts& counts = result.counts;
  StampOrderedPlayer player(reorder_window_s, pipeline, &result, on_frame);
  rosbag::View view(bag, rosbag::TopicQuery(std::vector<std::string>{
                                   topics.image, topics.info, topics.imu, topics.range,
                                   topics.magnetometer, topics.truth}));
  for (const rosbag::MessageInstance& instance : view) {
    const std::string& topic = instance.getTopic();
    if (topic == topics.truth) {
      const geometry_msgs::PoseStamped::ConstPtr pose = instance.instantiate<geometry_msgs::PoseStamped>();
      if (pose) {
        result.truth.push_back(*pose);
        ++counts.truth_poses;
      } else {
        ++counts.messages_of_wrong_type;
      }
    } else if (topic == topics.image) {
      queueAs<sensor_msgs::Image>(instance, &counts.images, &counts, &player);
    } else if (topic == topics.info) {
      queueAs<sensor_msgs::CameraInfo>(instance, &counts.camera_infos, &counts, &player);
    } else if (topic == topics.imu) {
      queueAs<sensor_msgs::Imu>(instance, &counts.imu, &counts, &player);
    } else if (topic == topics.range) {
      queueAs<sensor_msgs::Range>(instance, &counts.ranges, &counts, &player);
    } else if (topic == topics.magnetometer) {
      queueAs<sensor_msgs::MagneticField>(instance, &counts.magnetic_fields, &counts, &player);
    }
  }
  player.finish();
  return result;
}

std::vector<geometry_msgs::PoseStamped> readTruth(const rosbag::Bag& bag, const std::string& topic) {
  std::vector<geometry_msgs::PoseStamped> poses;
  rosbag::View view(bag, rosbag::TopicQuery(std::vector<std::string>{topic}));
  for (const rosbag::MessageInstance& instance : view) {
    const geometry_msgs::PoseStamped::ConstPtr pose = instance.instantiate<geometry_msgs::PoseStamped>();
    if (pose) poses.push_back(*pose);
  }
  return poses;
}

}  // namespace tools
}  // namespace beacon_landing
