// rostest: the estimator (nodelet or node, as the .test starts it) fed by synthetic_input_publisher.
// It publishes ~pose once per camera frame stamped with the frame's time, tf runway -> base_link
// (or runway -> ~odom_frame when given), a filled ~status, latched ~runway_markers, ~debug_image
// on demand, diagnostics and ~exposure_command (beside ~pose).
// Topic names come from private parameters so the same test runs in any namespace.
#include <beacon_landing/EstimatorStatus.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <std_msgs/Float64.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <set>
#include <vector>

#include "wait_for.hpp"

namespace {

using beacon_landing::test::waitFor;

std::string param(const std::string& name) {
  std::string value;
  EXPECT_TRUE(ros::param::get("~" + name, value)) << "the test needs ~" << name;
  return value;
}

TEST(LandingEstimatorRos, PublishesOnePosePerCameraFrame) {
  ros::NodeHandle nh;
  const int frames = ros::param::param("~frames", 30);
  std::vector<ros::Time> image_stamps;
  std::vector<geometry_msgs::PoseWithCovarianceStamped> poses;
  const ros::Subscriber image_sub = nh.subscribe<sensor_msgs::Image>(
      param("image_topic"), 100,
      [&](const sensor_msgs::ImageConstPtr& msg) { image_stamps.push_back(msg->header.stamp); });
  const ros::Subscriber pose_sub = nh.subscribe<geometry_msgs::PoseWithCovarianceStamped>(
      param("pose_topic"), 100,
      [&](const geometry_msgs::PoseWithCovarianceStampedConstPtr& msg) { poses.push_back(*msg); });

  ASSERT_TRUE(waitFor([&] { return static_cast<int>(image_stamps.size()) >= frames; }, 60.0))
      << "saw " << image_stamps.size() << " of " << frames << " frames";
  const std::set<ros::Time> frame_stamps(image_stamps.begin(), image_stamps.end());
  const ros::Time first_frame = *frame_stamps.begin();
  const ros::Time last_frame = *frame_stamps.rbegin();
  waitFor([&] { return !poses.empty() && poses.back().header.stamp >= last_frame; }, 5.0);
  ASSERT_FALSE(poses.empty());

  std::set<ros::Time> pose_stamps;
  for (const auto& pose : poses) {
    // Frames from before this test subscribed, or after it stopped looking.
    if (pose.header.stamp < first_frame || pose.header.stamp > last_frame) continue;
    EXPECT_EQ(pose.header.frame_id, "runway");
    EXPECT_TRUE(pose_stamps.insert(pose.header.stamp).second) << "two poses for one frame";
    EXPECT_GT(pose.pose.covariance[0], 0.0);
    EXPECT_GT(pose.pose.covariance[35], 0.0);
    EXPECT_TRUE(frame_stamps.count(pose.header.stamp))
        << "pose stamped " << pose.header.stamp << " matches no frame";
  }
  ASSERT_FALSE(pose_stamps.empty());
  // Once running (the first frames may wait for tf and IMU), every frame gives a pose; under the
  // sanitizers most of them do.
  int missed = 0;
  for (const ros::Time& stamp : frame_stamps) {
    if (stamp > *pose_stamps.begin() && !pose_stamps.count(stamp)) ++missed;
  }
  const int allowed_missed = beacon_landing::test::runUnderSanitizers() ? frames / 4 : 0;
  EXPECT_LE(missed, allowed_missed);
  EXPECT_GE(static_cast<int>(pose_stamps.size()), frames - 3 - allowed_missed);
}

TEST(LandingEstimatorRos, PublishesTfStatusMarkersAndDiagnostics) {
  ros::NodeHandle nh;
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  EXPECT_TRUE(buffer.canTransform("runway", "base_link", ros::Time(0), ros::Duration(10.0)))
      << "no tf runway -> base_link";
  std::string odom_frame;
  if (ros::param::get("~odom_frame", odom_frame)) {  // then it is the estimator's child, amcl-style
    EXPECT_TRUE(buffer.canTransform("runway", odom_frame, ros::Time(0), ros::Duration(5.0)))
        << "no tf runway -> " << odom_frame;
  }

  beacon_landing::EstimatorStatus status;
  bool has_status = false;
  const ros::Subscriber status_sub = nh.subscribe<beacon_landing::EstimatorStatus>(
      param("status_topic"), 10, [&](const beacon_landing::EstimatorStatusConstPtr& msg) {
        status = *msg;
        has_status = true;
      });
  visualization_msgs::MarkerArray markers;
  const ros::Subscriber markers_sub = nh.subscribe<visualization_msgs::MarkerArray>(
      param("markers_topic"), 1, [&](const visualization_msgs::MarkerArrayConstPtr& msg) { markers = *msg; });
  bool has_estimator_diagnostics = false;
  const ros::Subscriber diagnostics_sub = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 10, [&](const diagnostic_msgs::DiagnosticArrayConstPtr& msg) {
        for (const auto& entry : msg->status) {
          if (entry.name.find("landing estimator") != std::string::npos) has_estimator_diagnostics = true;
        }
      });

  ASSERT_TRUE(
      waitFor([&] { return has_status && !markers.markers.empty() && has_estimator_diagnostics; }, 20.0))
      << "status " << has_status << ", markers " << markers.markers.size() << ", diagnostics "
      << has_estimator_diagnostics;
  EXPECT_FALSE(status.state_name.empty());
  EXPECT_EQ(status.particle_count, 2000u);
  EXPECT_GT(status.detections, 0u);
  EXPECT_GT(status.processing_time_ms, 0.0f);
  EXPECT_GE(status.latency_ms, status.processing_time_ms);
  EXPECT_GT(status.position_sigma_m, 0.0f);
  EXPECT_EQ(markers.markers[0].points.size(), 8u) << "the beacons of config/landing_estimator.yaml";
  EXPECT_EQ(markers.markers[0].header.frame_id, "runway");
}

TEST(LandingEstimatorRos, PublishesAnExposureCommand) {
  ros::NodeHandle nh;
  const std::string pose_topic = param("pose_topic");
  const std::string exposure_topic = pose_topic.substr(0, pose_topic.rfind('/') + 1) + "exposure_command";
  std::vector<double> commands;
  const ros::Subscriber sub = nh.subscribe<std_msgs::Float64>(
      exposure_topic, 100, [&](const std_msgs::Float64ConstPtr& msg) { commands.push_back(msg->data); });
  ASSERT_TRUE(waitFor([&] { return commands.size() >= 5; }, 20.0)) << "nothing on " << exposure_topic;
  for (double command : commands) {
    EXPECT_TRUE(std::isfinite(command) && command > 0.0) << command;
  }
}

TEST(LandingEstimatorRos, DrawsTheDebugImageWhenSomeoneLooks) {
  ros::NodeHandle nh;
  sensor_msgs::ImageConstPtr debug_image;
  const ros::Subscriber sub = nh.subscribe<sensor_msgs::Image>(
      param("debug_image_topic"), 1, [&](const sensor_msgs::ImageConstPtr& msg) { debug_image = msg; });
  ASSERT_TRUE(waitFor([&] { return debug_image != nullptr; }, 20.0));
  EXPECT_EQ(debug_image->encoding, "bgr8");
  EXPECT_EQ(debug_image->width, 640u);
  EXPECT_EQ(debug_image->height, 480u);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_landing_estimator_ros");
  ros::NodeHandle nh;  // keeps the node alive across the tests
  return RUN_ALL_TESTS();
}
