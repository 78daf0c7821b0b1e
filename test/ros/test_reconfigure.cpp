// rostest (reconfigure.test): calls the estimator's dynamic_reconfigure service. A smaller
// detector_max_detections caps ~status.detections from then on; values inside the .cfg's ranges
// that start-up validation refuses (significant_bits 4, a window taller than the 480-row image)
// are answered with the running values and change nothing.
#include <beacon_landing/EstimatorStatus.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <string>

#include "wait_for.hpp"

namespace {

using beacon_landing::test::waitFor;

/*! Sets one integer parameter; returns the value the server answers with. */
int setInt(const std::string& name, int value) {
  dynamic_reconfigure::Reconfigure request;
  dynamic_reconfigure::IntParameter parameter;
  parameter.name = name;
  parameter.value = value;
  request.request.config.ints.push_back(parameter);
  EXPECT_TRUE(ros::service::call("landing_estimator/set_parameters", request)) << name;
  for (const auto& answered : request.response.config.ints) {
    if (answered.name == name) return answered.value;
  }
  ADD_FAILURE() << name << " missing from the answer";
  return -1;
}

TEST(Reconfigure, NewValuesTakeEffectAndInvalidOnesAreRefused) {
  ros::NodeHandle nh;
  beacon_landing::EstimatorStatus last;
  int received = 0;
  const ros::Subscriber sub = nh.subscribe<beacon_landing::EstimatorStatus>(
      "landing_estimator/status", 20, [&](const beacon_landing::EstimatorStatusConstPtr& msg) {
        last = *msg;
        ++received;
      });
  ASSERT_TRUE(ros::service::waitForService("landing_estimator/set_parameters", ros::Duration(30.0)));
  ASSERT_TRUE(waitFor([&] { return received >= 5; }, 30.0));
  ASSERT_GT(last.detections, 3u) << "the synthetic frames show all eight beacons";

  EXPECT_EQ(setInt("detector_max_detections", 3), 3);
  const int before = received;
  ASSERT_TRUE(waitFor([&] { return received >= before + 5; }, 20.0));
  EXPECT_LE(last.detections, 3u) << "the new cap applies from the next frame on";

  // Inside the .cfg's ranges, refused by the same checks as at start: the running value stays.
  EXPECT_EQ(setInt("detector_significant_bits", 4), 0);
  EXPECT_EQ(setInt("detector_window_px", 500), 48);
  const int after_refusals = received;
  ASSERT_TRUE(waitFor([&] { return received >= after_refusals + 3; }, 20.0));
  EXPECT_LE(last.detections, 3u) << "a refused request changes nothing else";

  EXPECT_EQ(setInt("detector_max_detections", 64), 64);
  const int restored = received;
  ASSERT_TRUE(waitFor([&] { return received >= restored + 5; }, 20.0));
  EXPECT_GT(last.detections, 3u);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_reconfigure");
  ros::NodeHandle keep_alive;
  return RUN_ALL_TESTS();
}
