/*! \file landing_sim_node.cpp
 *  The simulated landing published live. Private parameters: ~scenario (file, required), ~seed
 *  (default 1), ~rate_factor (default 1: real time; 2: twice as fast). Stamps are the wall
 *  clock at the start plus simulation time, so their spacing stays physical at any rate factor.
 *  Publishes camera/image_raw + camera/camera_info (image_transport), imu/data, altimeter,
 *  magnetometer, ground_truth/pose and the static sensor transforms, each at its stamp (frames
 *  are rendered up to 40 ms ahead); subscribes exposure_command (std_msgs/Float64, relative
 *  exposure), which applies from the next frame rendered.
 */

#include <geometry_msgs/PoseStamped.h>
#include <image_transport/image_transport.h>
#include <ros/ros.h>
#include <std_msgs/Float64.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include <algorithm>
#include <atomic>
#include <boost/make_shared.hpp>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>

#include "beacon_landing/sim/ros_messages.hpp"
#include "beacon_landing/sim/scenario.hpp"
#include "beacon_landing/sim/simulation_run.hpp"

namespace beacon_landing {
namespace sim {
namespace {

/*! Publishes each message at its stamp (wall clock), from a thread of its own. The simulation
 *  runs up to kRenderAheadS ahead of the wall clock, so that a frame is rendered before its
 *  stamp, as a camera exposes before it publishes: the image leaves at its stamp and not one
 *  rendering time later (the estimator's stamp-to-pose latency would count the renderer). */
class PacedPublisher {
 public:
  PacedPublisher(double rate_factor, std::atomic<bool>* keep_going)
      : rate_factor_(rate_factor), keep_going_(keep_going), wall_start_(ros::WallTime::now()),
        thread_([this] { publishLoop(); }) {}

  ~PacedPublisher() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      finished_ = true;
    }
    changed_.notify_all();
    thread_.join();
  }

  /*! Queues \p publish for the wall time of \p stamp; blocks while the simulation is more than
   *  kRenderAheadS ahead of it. */
  void schedule(double stamp, std::function<void()> publish) {
    const ros::WallTime due = dueTime(stamp);
    const ros::WallDuration ahead = due - ros::WallTime::now() - ros::WallDuration(kRenderAheadS);
    if (ahead > ros::WallDuration(0.0)) ahead.sleep();
    if (!ros::ok()) keep_going_->store(false);
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      queue_.push_back({due, std::move(publish)});
    }
    changed_.notify_all();
  }

 private:
  static constexpr double kRenderAheadS = 0.04;

  struct Pending {
    ros::WallTime due;
    std::function<void()> publish;
  };

  ros::WallTime dueTime(double stamp) const {
    return wall_start_ + ros::WallDuration((stamp - SimulationRun::kEpochS) / rate_factor_);
  }

  /*! Events come in stamp order: the front of the queue is always the next one due. */
  void publishLoop() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (true) {
      changed_.wait(lock, [this] { return finished_ || !queue_.empty(); });
      if (queue_.empty()) return;  // finished and drained
      Pending next = std::move(queue_.front());
      queue_.pop_front();
      lock.unlock();
      const ros::WallDuration ahead = next.due - ros::WallTime::now();
      if (ahead > ros::WallDuration(0.0)) ahead.sleep();
      if (ros::ok()) next.publish();
      lock.lock();
    }
  }

  double rate_factor_;
  std::atomic<bool>* keep_going_;
  ros::WallTime wall_start_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Pending> queue_;
  bool finished_ = false;
  std::thread thread_;  // last: starts once everything it uses is constructed
};

class PublishingSink : public SimulationSink {
 public:
  PublishingSink(ros::NodeHandle& nh, double rate_factor, std::atomic<bool>* keep_going)
      : transport_(nh),
        camera_(transport_.advertiseCamera("camera/image_raw", 2)),
        imu_(nh.advertise<sensor_msgs::Imu>("imu/data", 50)),
        range_(nh.advertise<sensor_msgs::Range>("altimeter", 10)),
        magnetic_(nh.advertise<sensor_msgs::MagneticField>("magnetometer", 20)),
        truth_(nh.advertise<geometry_msgs::PoseStamped>("ground_truth/pose", 10)),
        start_(ros::Time::now()),
        paced_(rate_factor, keep_going) {}

  void onStaticTransforms(double stamp, const std::vector<StaticTransform>& transforms) override {
    static_broadcaster_.sendTransform(toStaticTransformMessage(rosTime(stamp), transforms).transforms);
  }
  void onImage(double stamp, const cv::Mat& image, const CameraModel& camera) override {
    auto image_msg = boost::make_shared<sensor_msgs::Image>(toImageMessage(rosTime(stamp), image));
    auto info_msg = boost::make_shared<sensor_msgs::CameraInfo>(toCameraInfoMessage(rosTime(stamp), camera));
    paced_.schedule(stamp, [this, image_msg, info_msg] { camera_.publish(image_msg, info_msg); });
  }
  void onImu(double stamp, const ImuReading& reading) override {
    publishAt(stamp, imu_, toImuMessage(rosTime(stamp), reading));
  }
  void onRange(double stamp, const RangeReading& reading) override {
    publishAt(stamp, range_, toRangeMessage(rosTime(stamp), reading));
  }
  void onMagneticField(double stamp, const MagneticReading& reading) override {
    publishAt(stamp, magnetic_, toMagneticFieldMessage(rosTime(stamp), reading));
  }
  void onGroundTruth(double stamp, const TrajectoryState& truth) override {
    publishAt(stamp, truth_, toGroundTruthMessage(rosTime(stamp), truth));
  }

 private:
  ros::Time rosTime(double stamp) const { return start_ + ros::Duration(stamp - SimulationRun::kEpochS); }

  template <typename Message>
  void publishAt(double stamp, ros::Publisher& publisher, const Message& message) {
    auto shared = boost::make_shared<Message>(message);
    paced_.schedule(stamp, [&publisher, shared] { publisher.publish(shared); });
  }

  image_transport::ImageTransport transport_;
  image_transport::CameraPublisher camera_;
  ros::Publisher imu_, range_, magnetic_, truth_;
  tf2_ros::StaticTransformBroadcaster static_broadcaster_;
  ros::Time start_;
  PacedPublisher paced_;  // last: its thread publishes through the members above
};

}  // namespace
}  // namespace sim
}  // namespace beacon_landing

int main(int argc, char** argv) {
  using namespace beacon_landing::sim;
  ros::init(argc, argv, "landing_sim");
  ros::NodeHandle nh, pnh("~");
  std::string scenario_file;
  int seed = 1;
  double rate_factor = 1.0;
  pnh.param("seed", seed, seed);
  pnh.param("rate_factor", rate_factor, rate_factor);
  if (!pnh.getParam("scenario", scenario_file)) {
    ROS_FATAL("~scenario (path of a scenario YAML file) is required");
    return 1;
  }
  if (seed < 0 || !(rate_factor > 0.0) || !std::isfinite(rate_factor)) {
    ROS_FATAL("~seed must be >= 0 and ~rate_factor > 0 (got %d, %g)", seed, rate_factor);
    return 1;
  }
  Scenario scenario;
  std::string error;
  if (!loadScenario(scenario_file, &scenario, &error)) {
    ROS_FATAL("%s", error.c_str());
    return 1;
  }
  std::unique_ptr<SimulationRun> run = SimulationRun::create(scenario, static_cast<std::uint64_t>(seed), &error);
  if (!run) {
    ROS_FATAL("%s: %s", scenario_file.c_str(), error.c_str());
    return 1;
  }
  const ros::Subscriber exposure = nh.subscribe<std_msgs::Float64>(
      "exposure_command", 1, [&run](const std_msgs::Float64::ConstPtr& msg) {
        if (msg->data > 0.0 && std::isfinite(msg->data)) {
          run->setExposure(msg->data);
        } else {
          ROS_WARN_THROTTLE(5.0, "exposure_command %g ignored: must be positive and finite", msg->data);
        }
      });
  ros::AsyncSpinner spinner(1);  // serves exposure_command while run() streams
  spinner.start();
  std::atomic<bool> keep_going(true);
  PublishingSink sink(nh, rate_factor, &keep_going);
  const double duration = scenario.max_duration_s > 0.0 ? std::min(scenario.max_duration_s, run->trajectory().endTime())
                                                         : run->trajectory().endTime();
  ROS_INFO("landing_sim: scenario '%s', seed %d, %.1f s at %gx real time", scenario.name.c_str(), seed, duration,
           rate_factor);
  run->run(&sink, 0.0, &keep_going);
  ROS_INFO("landing_sim: done");
  return 0;
}
