// rostest (estimator_outputs.test): the estimator's diagnostics, ~guidance and the integrity and
// latency fields of ~status, against the configuration given in the .test file.
#include <beacon_landing/ApproachGuidance.h>
#include <beacon_landing/EstimatorStatus.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <cmath>
#include <map>
#include <string>

#include "wait_for.hpp"

namespace {

using beacon_landing::test::waitFor;

/*! The newest status of each diagnostic task whose name contains one of a few words. */
struct DiagnosticsSeen {
  std::map<std::string, diagnostic_msgs::DiagnosticStatus> by_task;

  const diagnostic_msgs::DiagnosticStatus* find(const std::string& part) const {
    for (const auto& entry : by_task) {
      if (entry.first.find(part) != std::string::npos) return &entry.second;
    }
    return nullptr;
  }
};

std::string value(const diagnostic_msgs::DiagnosticStatus& status, const std::string& key_part) {
  for (const auto& kv : status.values) {
    if (kv.key.find(key_part) != std::string::npos) return kv.value;
  }
  return "";
}

TEST(EstimatorOutputs, DiagnosticsReportRatesDelaysStateSpreadLatencyAndHardwareId) {
  ros::NodeHandle nh;
  DiagnosticsSeen seen;
  const ros::Subscriber sub = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 50, [&](const diagnostic_msgs::DiagnosticArrayConstPtr& msg) {
        for (const auto& status : msg->status) seen.by_task[status.name] = status;
      });
  // Wait until the estimator has published frames for a while (latency median, rates settled).
  ASSERT_TRUE(waitFor(
      [&] {
        const auto* main = seen.find("landing estimator");
        const auto* camera = seen.find("camera topic status");
        return main && camera && !value(*main, "latency image stamp").empty() &&
               camera->level == diagnostic_msgs::DiagnosticStatus::OK;
      },
      60.0))
      << "no settled diagnostics";

  const diagnostic_msgs::DiagnosticStatus& main = *seen.find("landing estimator");
  EXPECT_EQ(main.hardware_id, "ir-camera-sn-0042");
  EXPECT_FALSE(value(main, "state").empty());
  EXPECT_FALSE(value(main, "position sigma (m)").empty());
  EXPECT_EQ(value(main, "position sigma warn/error"), "5.0 / 25.0");
  const double stamp_latency = std::stod(value(main, "latency image stamp to pose"));
  const double callback_latency = std::stod(value(main, "latency callback to pose"));
  EXPECT_GT(stamp_latency, 0.0);
  EXPECT_LT(stamp_latency, 1000.0);
  EXPECT_GE(stamp_latency, callback_latency);
  EXPECT_FALSE(value(main, "integrity").empty());

  // Rates against the ranges of the .test file: camera 10 Hz in [8, 12] OK, IMU 100 Hz below
  // its 300 Hz minimum WARN, altimeter 20 Hz OK, magnetometer never published ERROR.
  const auto* camera = seen.find("camera topic status");
  const auto* imu = seen.find("imu topic status");
  const auto* altimeter = seen.find("altimeter topic status");
  const auto* magnetometer = seen.find("magnetometer topic status");
  ASSERT_TRUE(camera && imu && altimeter && magnetometer);
  EXPECT_EQ(camera->hardware_id, "ir-camera-sn-0042");
  EXPECT_NEAR(std::stod(value(*camera, "Actual frequency")), 10.0, 3.0);  // publisher timer jitter
  EXPECT_EQ(value(*camera, "Minimum acceptable frequency").substr(0, 3), "7.2");  // 8 Hz - 10 %
  // WARN for the rate; a sanitizer build under load may also see IMU stamps older than the
  // delay bound, which raises it to ERROR (one CI run did): the rate's verdict must be there.
  EXPECT_GE(imu->level, diagnostic_msgs::DiagnosticStatus::WARN) << imu->message;
  EXPECT_NE(imu->message.find("Frequency too low"), std::string::npos) << imu->message;
  EXPECT_NEAR(std::stod(value(*imu, "Actual frequency")), 100.0, 40.0);  // a loaded machine's timer
  EXPECT_EQ(altimeter->level, diagnostic_msgs::DiagnosticStatus::OK) << altimeter->message;
  EXPECT_EQ(magnetometer->level, diagnostic_msgs::DiagnosticStatus::ERROR) << magnetometer->message;
  // Stamp delays (TimeStampStatus): the synthetic input is stamped when published.
  const std::string earliest = value(*camera, "Earliest timestamp delay");
  ASSERT_FALSE(earliest.empty());
  EXPECT_GE(std::stod(earliest), 0.0);
  EXPECT_LT(std::stod(value(*camera, "Latest timestamp delay")), 0.25);
}

TEST(EstimatorOutputs, GuidanceAndStatusDescribeTheSameFrameAsThePose) {
  ros::NodeHandle nh;
  std::map<ros::Time, geometry_msgs::PoseWithCovarianceStamped> poses;
  std::map<ros::Time, beacon_landing::EstimatorStatus> statuses;
  std::map<ros::Time, beacon_landing::ApproachGuidance> guidance;
  const ros::Subscriber pose_sub = nh.subscribe<geometry_msgs::PoseWithCovarianceStamped>(
      "landing_estimator/pose", 50,
      [&](const geometry_msgs::PoseWithCovarianceStampedConstPtr& msg) { poses[msg->header.stamp] = *msg; });
  const ros::Subscriber status_sub = nh.subscribe<beacon_landing::EstimatorStatus>(
      "landing_estimator/status", 50,
      [&](const beacon_landing::EstimatorStatusConstPtr& msg) { statuses[msg->header.stamp] = *msg; });
  const ros::Subscriber guidance_sub = nh.subscribe<beacon_landing::ApproachGuidance>(
      "landing_estimator/guidance", 50,
      [&](const beacon_landing::ApproachGuidanceConstPtr& msg) { guidance[msg->header.stamp] = *msg; });
  ASSERT_TRUE(waitFor([&] { return guidance.size() >= 40 && statuses.size() >= 40; }, 60.0));
  ros::WallDuration(0.2).sleep();
  ros::spinOnce();

  int compared = 0, tracked = 0, tracked_with_integrity = 0;
  std::map<std::string, int> verdicts;
  for (const auto& entry : guidance) {
    const auto pose = poses.find(entry.first);
    const auto status = statuses.find(entry.first);
    if (pose == poses.end() || status == statuses.end()) continue;
    ++compared;
    const beacon_landing::ApproachGuidance& g = entry.second;
    const auto& p = pose->second.pose.pose.position;
    const auto& c = pose->second.pose.covariance;
    EXPECT_EQ(g.header.frame_id, "runway");
    EXPECT_DOUBLE_EQ(g.glide_slope_deg, 3.5);
    EXPECT_NEAR(g.along_track_distance_m, -p.x, 1e-6);
    EXPECT_NEAR(g.lateral_deviation_m, p.y, 1e-6);
    const double path_height = -p.x * std::tan(3.5 * M_PI / 180.0);
    EXPECT_NEAR(g.height_above_glide_path_m, p.z - path_height, 1e-6);
    EXPECT_NEAR(g.along_track_sigma_m, std::sqrt(c[0]), 1e-6);
    EXPECT_NEAR(g.lateral_sigma_m, std::sqrt(c[7]), 1e-6);
    EXPECT_GT(g.height_above_glide_path_sigma_m, 0.0);
    EXPECT_EQ(g.state, status->second.state);
    EXPECT_EQ(g.integrity_ok, status->second.integrity_ok);

    const beacon_landing::EstimatorStatus& s = status->second;
    EXPECT_GT(s.stamp_latency_ms, 0.0f);
    EXPECT_GE(s.stamp_latency_ms + 0.5f, s.latency_ms);  // stamp latency includes the callback's
    EXPECT_GE(s.horizontal_protection_level_m, 0.0f);
    EXPECT_EQ(s.integrity_ok, s.integrity_verdict == beacon_landing::EstimatorStatus::INTEGRITY_OK);
    EXPECT_FALSE(s.integrity_verdict_name.empty());
    EXPECT_GE(s.alias_probability, 0.0f);
    EXPECT_LE(s.alias_probability, 1.0f);
    if (s.state == beacon_landing::EstimatorStatus::TRACKING) {
      ++tracked;
      ++verdicts[s.integrity_verdict_name];
    }
    if (s.state == beacon_landing::EstimatorStatus::TRACKING && s.integrity_ok) {
      ++tracked_with_integrity;
      EXPECT_GT(s.horizontal_protection_level_m, 0.0f);
      EXPECT_GT(s.vertical_protection_level_m, 0.0f);
      EXPECT_LE(s.residual_chi_square, s.residual_chi_square_threshold);
      EXPECT_EQ(s.residual_degrees_of_freedom % 2, 0u);
      EXPECT_GE(s.residual_degrees_of_freedom, 2u);  // at least 4 beacons matched
      EXPECT_LE(s.alias_probability, 1e-3f);          // integrity means the aliases are ruled out
    }
  }
  EXPECT_GE(compared, 30);
  // The synthetic scene is fault-free: once tracking, integrity holds on most frames.
  std::string summary;
  for (const auto& v : verdicts) summary += v.first + " " + std::to_string(v.second) + "  ";
  EXPECT_GT(tracked, 0);
  EXPECT_GE(tracked_with_integrity, tracked * 8 / 10) << summary;
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_estimator_outputs");
  ros::NodeHandle keep_alive;
  return RUN_ALL_TESTS();
}
