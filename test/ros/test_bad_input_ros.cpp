// rostest (bad_input.test): the nodelet fed by synthetic_input_publisher whose first
// ~faulty_s seconds are bad (images without camera_info, IMU with a NaN rate). The node must
// warn, throttled, naming the problem and the topics (/rosout), count the rejections and flag
// the missing camera_info in /diagnostics, and track once the input is good.
#include <beacon_landing/EstimatorStatus.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>

#include <string>
#include <vector>

#include "wait_for.hpp"

namespace {

using beacon_landing::test::waitFor;

bool mentions(const std::string& text, const std::vector<std::string>& parts) {
  for (const std::string& part : parts) {
    if (text.find(part) == std::string::npos) return false;
  }
  return true;
}

TEST(BadInputRos, WarnsCountsAndRecovers) {
  ros::NodeHandle nh;
  const double faulty_s = ros::param::param("~faulty_s", 8.0);
  std::vector<rosgraph_msgs::Log> warnings;
  const ros::Subscriber rosout_sub =
      nh.subscribe<rosgraph_msgs::Log>("/rosout", 1000, [&](const rosgraph_msgs::LogConstPtr& msg) {
        if (msg->level >= rosgraph_msgs::Log::WARN) warnings.push_back(*msg);
      });
  bool camera_info_flagged = false;
  unsigned long imu_rejections = 0;
  const ros::Subscriber diagnostics_sub = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 10, [&](const diagnostic_msgs::DiagnosticArrayConstPtr& msg) {
        for (const auto& entry : msg->status) {
          if (entry.name.find("landing estimator") == std::string::npos) continue;
          // The task merges this into its summary, after the state.
          if (entry.message.find("images without camera_info") != std::string::npos) {
            camera_info_flagged = true;
          }
          for (const auto& pair : entry.values) {
            if (pair.key == "rejected imu: non-finite value") imu_rejections = std::stoul(pair.value);
          }
        }
      });
  std::string state;
  const ros::Subscriber status_sub = nh.subscribe<beacon_landing::EstimatorStatus>(
      "landing_estimator/status", 10,
      [&](const beacon_landing::EstimatorStatusConstPtr& msg) { state = msg->state_name; });

  const auto count_warnings = [&](const std::vector<std::string>& parts) {
    int n = 0;
    for (const auto& warning : warnings) n += mentions(warning.msg, parts) ? 1 : 0;
    return n;
  };
  const std::vector<std::string> camera_info_warning = {"/camera/image_raw", "no camera_info on",
                                                        "/camera/camera_info"};
  const std::vector<std::string> imu_warning = {"imu on /imu/data", "non-finite value"};
  ASSERT_TRUE(waitFor([&] { return count_warnings(camera_info_warning) > 0; }, faulty_s + 10.0))
      << "no warning naming both camera topics";
  ASSERT_TRUE(waitFor([&] { return camera_info_flagged && imu_rejections > 100; }, 10.0))
      << "diagnostics: camera_info flagged " << camera_info_flagged << ", IMU rejections " << imu_rejections;

  ASSERT_TRUE(waitFor([&] { return state == "TRACKING"; }, faulty_s + 30.0))
      << "not TRACKING after the input turned good (state " << state << ")";
  // 100 bad IMU messages a second for faulty_s, one warning per 5 s (one more for the timing).
  const int imu_warnings = count_warnings(imu_warning);
  EXPECT_GE(imu_warnings, 1);
  EXPECT_LE(imu_warnings, static_cast<int>(faulty_s / 5.0) + 2);
  EXPECT_LE(count_warnings(camera_info_warning), static_cast<int>(faulty_s / 5.0) + 2);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_bad_input_ros");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
