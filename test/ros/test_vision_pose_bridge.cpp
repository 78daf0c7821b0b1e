// Feeds the bridge a known estimate on landing_estimator/pose and checks what arrives on
// /mavros/vision_pose/pose_cov against the rotation worked out here from first principles:
// ENU yaw of the runway = 90 deg - azimuth, p_map = Rz * p_runway + origin, q_map = Rz * q,
// covariance blocks rotated by Rz. Also the static tf map -> runway, and that a pose in another
// frame is not bridged.
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Received {
  std::vector<geometry_msgs::PoseWithCovarianceStamped> poses;
};

geometry_msgs::PoseWithCovarianceStamped knownEstimate(const std::string& frame) {
  geometry_msgs::PoseWithCovarianceStamped msg;
  msg.header.frame_id = frame;
  msg.header.stamp = ros::Time(1234.5);
  msg.pose.pose.position.x = -800.0;  // 800 m before the landing point
  msg.pose.pose.position.y = 12.0;    // left of the centreline
  msg.pose.pose.position.z = 42.0;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-0.03, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitX()));
  msg.pose.pose.orientation.w = q.w();
  msg.pose.pose.orientation.x = q.x();
  msg.pose.pose.orientation.y = q.y();
  msg.pose.pose.orientation.z = q.z();
  // A full covariance: along-track 9 m^2, cross 1 m^2, correlated, and rotational terms.
  const double variances[6] = {9.0, 1.0, 0.5, 1e-4, 2e-4, 3e-4};
  for (int i = 0; i < 6; ++i) msg.pose.covariance[i * 6 + i] = variances[i];
  msg.pose.covariance[0 * 6 + 1] = msg.pose.covariance[1 * 6 + 0] = 1.5;
  msg.pose.covariance[3 * 6 + 5] = msg.pose.covariance[5 * 6 + 3] = 5e-5;
  msg.pose.covariance[0 * 6 + 5] = msg.pose.covariance[5 * 6 + 0] = 0.01;
  return msg;
}

TEST(VisionPoseBridge, PublishesTheEstimateRotatedIntoEnu) {
  ros::NodeHandle nh, pnh("~");
  double azimuth_deg = 0.0;
  std::vector<double> origin;
  ASSERT_TRUE(pnh.getParam("runway_azimuth_deg", azimuth_deg));
  ASSERT_TRUE(pnh.getParam("landing_point_in_map", origin));
  ASSERT_EQ(origin.size(), 3u);

  Received received;
  ros::Subscriber sub = nh.subscribe<geometry_msgs::PoseWithCovarianceStamped>(
      "/mavros/vision_pose/pose_cov", 10,
      [&](const geometry_msgs::PoseWithCovarianceStampedConstPtr& msg) { received.poses.push_back(*msg); });
  ros::Publisher pub = nh.advertise<geometry_msgs::PoseWithCovarianceStamped>("landing_estimator/pose", 10);
  tf2_ros::Buffer tf_buffer;
  tf2_ros::TransformListener tf_listener(tf_buffer);

  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(20.0);
  while ((pub.getNumSubscribers() == 0 || sub.getNumPublishers() == 0) && ros::WallTime::now() < deadline) {
    ros::WallDuration(0.05).sleep();
    ros::spinOnce();
  }
  ASSERT_GT(pub.getNumSubscribers(), 0u);
  pub.publish(knownEstimate("not_the_runway"));  // must be refused
  ros::WallDuration(0.3).sleep();
  const geometry_msgs::PoseWithCovarianceStamped estimate = knownEstimate("runway");
  pub.publish(estimate);
  while (received.poses.empty() && ros::WallTime::now() < deadline) {
    ros::WallDuration(0.05).sleep();
    ros::spinOnce();
  }
  ros::WallDuration(0.3).sleep();
  ros::spinOnce();
  ASSERT_EQ(received.poses.size(), 1u) << "exactly the runway-frame estimate is bridged";
  const geometry_msgs::PoseWithCovarianceStamped& out = received.poses.front();
  EXPECT_EQ(out.header.frame_id, "map");
  EXPECT_EQ(out.header.stamp, estimate.header.stamp);

  // 107 deg true: the landing direction points east-south-east, ENU yaw -17 deg.
  const double yaw = (90.0 - azimuth_deg) * kPi / 180.0;
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double x = estimate.pose.pose.position.x, y = estimate.pose.pose.position.y;
  EXPECT_NEAR(out.pose.pose.position.x, c * x - s * y + origin[0], 1e-9);
  EXPECT_NEAR(out.pose.pose.position.y, s * x + c * y + origin[1], 1e-9);
  EXPECT_NEAR(out.pose.pose.position.z, estimate.pose.pose.position.z + origin[2], 1e-9);
  // Flying along the runway (yaw 0.05 rad in the runway frame) is ENU yaw -17 deg + 0.05 rad.
  const Eigen::Quaterniond q_runway(estimate.pose.pose.orientation.w, estimate.pose.pose.orientation.x,
                                    estimate.pose.pose.orientation.y, estimate.pose.pose.orientation.z);
  const Eigen::Quaterniond q_map(out.pose.pose.orientation.w, out.pose.pose.orientation.x,
                                 out.pose.pose.orientation.y, out.pose.pose.orientation.z);
  const Eigen::Quaterniond expected = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * q_runway;
  EXPECT_LT(q_map.angularDistance(expected), 1e-9);
  const Eigen::Vector3d heading_map = q_map * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::atan2(heading_map.y(), heading_map.x()), yaw + 0.05, 1e-3);

  // Covariance: R C R^T with R = diag(Rz, Rz). Check entries worked out by hand.
  auto in = [&](int i, int j) { return estimate.pose.covariance[i * 6 + j]; };
  auto got = [&](int i, int j) { return out.pose.covariance[i * 6 + j]; };
  EXPECT_NEAR(got(0, 0), c * c * in(0, 0) - 2 * c * s * in(0, 1) + s * s * in(1, 1), 1e-9);
  EXPECT_NEAR(got(1, 1), s * s * in(0, 0) + 2 * c * s * in(0, 1) + c * c * in(1, 1), 1e-9);
  EXPECT_NEAR(got(0, 1), c * s * (in(0, 0) - in(1, 1)) + (c * c - s * s) * in(0, 1), 1e-9);
  EXPECT_NEAR(got(2, 2), in(2, 2), 1e-12);
  EXPECT_NEAR(got(5, 5), in(5, 5), 1e-12);  // yaw variance is invariant under a yaw rotation
  EXPECT_NEAR(got(3, 3), c * c * in(3, 3) + s * s * in(4, 4), 1e-12);
  EXPECT_NEAR(got(0, 5), c * in(0, 5) - s * in(1, 5), 1e-12);
  double trace_in = 0.0, trace_out = 0.0;
  for (int i = 0; i < 6; ++i) {
    trace_in += in(i, i);
    trace_out += got(i, i);
    for (int j = 0; j < 6; ++j) EXPECT_NEAR(got(i, j), got(j, i), 1e-12);
  }
  EXPECT_NEAR(trace_out, trace_in, 1e-9);

  // The static transform the bridge used is on tf.
  geometry_msgs::TransformStamped map_runway;
  ASSERT_TRUE(tf_buffer.canTransform("map", "runway", ros::Time(0), ros::Duration(5.0)));
  map_runway = tf_buffer.lookupTransform("map", "runway", ros::Time(0));
  EXPECT_NEAR(map_runway.transform.translation.x, origin[0], 1e-9);
  EXPECT_NEAR(map_runway.transform.translation.y, origin[1], 1e-9);
  const auto& r = map_runway.transform.rotation;
  EXPECT_NEAR(2.0 * std::atan2(r.z, r.w), yaw, 1e-9);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_vision_pose_bridge");
  ros::NodeHandle keep_alive;
  return RUN_ALL_TESTS();
}
