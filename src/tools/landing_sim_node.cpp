/*! \file landing_sim_node.cpp
 *  The simulated landing published live. Private parameters: ~scenario (file, required), ~seed
 *  (default 1), ~rate_factor (default 1: real time; 2: twice as fast). Stamps are the wall
 *  clock at the start plus simulation time, so their spacing stays physical at any rate factor.
 *  Publishes camera/image_raw + camera/camera_info (image_transport), imu/data, altimeter,
 *  magnetometer, ground_truth/pose and the static sensor transforms; subscribes
 *  exposure_command (std_msgs/Float64, relative exposure).
 */

#include <geometry_msgs/PoseStamped.h>
#include <image_transport/image_transport.h>
#include <ros/ros.h>
#include <std_msgs/Float64.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include <algorithm>
#include <atomic>
#include <cmath>

#include "beacon_landing/sim/ros_messages.hpp"
#include "beacon_landing/sim/scenario.hpp"
#include "beacon_landing/sim/simulation_run.hpp"

namespace beacon_landing {
namespace sim {
namespace {

class PublishingSink : public SimulationSink {
 public:
  PublishingSink(ros::NodeHandle& nh, double rate_factor, std::atomic<bool>* keep_going)
      : transport_(nh),
        camera_(transport_.advertiseCamera("camera/image_raw", 2)),
        imu_(nh.advertise<sensor_msgs::Imu>("imu/data", 50)),
        range_(nh.advertise<sensor_msgs::Range>("altimeter", 10)),
        magnetic_(nh.advertise<sensor_msgs::MagneticField>("magnetometer", 20)),
        truth_(nh.advertise<geometry_msgs::PoseStamped>("ground_truth/pose", 10)),
        rate_factor_(rate_factor),
        keep_going_(keep_going),
        start_(ros::Time::now()),
        wall_start_(ros::WallTime::now()) {}

  void onStaticTransforms(double stamp, const std::vector<StaticTransform>& transforms) override {
    static_broadcaster_.sendTransform(toStaticTransformMessage(rosTime(stamp), transforms).transforms);
  }
  void onImage(double stamp, const cv::Mat& image, const CameraModel& camera) override {
    waitFor(stamp);
    camera_.publish(toImageMessage(rosTime(stamp), image), toCameraInfoMessage(rosTime(stamp), camera));
  }
  void onImu(double stamp, const ImuReading& reading) override {
    waitFor(stamp);
    imu_.publish(toImuMessage(rosTime(stamp), reading));
  }
  void onRange(double stamp, const RangeReading& reading) override {
    waitFor(stamp);
    range_.publish(toRangeMessage(rosTime(stamp), reading));
  }
  void onMagneticField(double stamp, const MagneticReading& reading) override {
    waitFor(stamp);
    magnetic_.publish(toMagneticFieldMessage(rosTime(stamp), reading));
  }
  void onGroundTruth(double stamp, const TrajectoryState& truth) override {
    waitFor(stamp);
    truth_.publish(toGroundTruthMessage(rosTime(stamp), truth));
  }

 private:
  ros::Time rosTime(double stamp) const { return start_ + ros::Duration(stamp - SimulationRun::kEpochS); }

  void waitFor(double stamp) {
    const ros::WallTime due = wall_start_ + ros::WallDuration((stamp - SimulationRun::kEpochS) / rate_factor_);
    const ros::WallDuration ahead = due - ros::WallTime::now();
    if (ahead > ros::WallDuration(0.0)) ahead.sleep();
    if (!ros::ok()) keep_going_->store(false);
  }

  image_transport::ImageTransport transport_;
  image_transport::CameraPublisher camera_;
  ros::Publisher imu_, range_, magnetic_, truth_;
  tf2_ros::StaticTransformBroadcaster static_broadcaster_;
  double rate_factor_;
  std::atomic<bool>* keep_going_;
  ros::Time start_;
  ros::WallTime wall_start_;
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
