// rostest: a nodelet manager runs; each bad parameter set makes a freshly loaded estimator
// nodelet refuse to start with a FATAL message naming the parameter, advertise nothing, and
// leave the manager alive (issue 6, case 12).
#include <gtest/gtest.h>
#include <nodelet/NodeletList.h>
#include <nodelet/NodeletLoad.h>
#include <nodelet/NodeletUnload.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace {

const std::string kManager = "/landing_manager";

XmlRpc::XmlRpcValue beaconList(const std::vector<std::pair<double, double>>& beacons) {
  XmlRpc::XmlRpcValue list;
  list.setSize(static_cast<int>(beacons.size()));
  for (size_t i = 0; i < beacons.size(); ++i) {
    list[static_cast<int>(i)].setSize(2);
    list[static_cast<int>(i)][0] = beacons[i].first;
    list[static_cast<int>(i)][1] = beacons[i].second;
  }
  return list;
}

struct BadCase {
  std::string nodelet;
  std::string key;
  XmlRpc::XmlRpcValue value;
};

class BadParameterTest : public ::testing::TestWithParam<int> {};

std::vector<BadCase> badCases() {
  return {
      {"empty_beacons", "runway/beacons", beaconList({})},
      {"negative_particles", "filter/particle_count", XmlRpc::XmlRpcValue(-5)},
      {"nan_k_sigma", "detector/k_sigma", XmlRpc::XmlRpcValue(std::nan(""))},
      {"window_as_text", "detector/window_px", XmlRpc::XmlRpcValue("large")},
      {"same_frames", "base_frame", XmlRpc::XmlRpcValue("runway")},
  };
}

TEST_P(BadParameterTest, RefusesToStartNamingTheParameterAndTheManagerSurvives) {
  const BadCase bad = badCases()[GetParam()];
  ros::NodeHandle nh;
  std::vector<rosgraph_msgs::Log> errors;
  const ros::Subscriber rosout =
      nh.subscribe<rosgraph_msgs::Log>("/rosout", 100, [&](const rosgraph_msgs::LogConstPtr& msg) {
        if (msg->level >= rosgraph_msgs::Log::ERROR) errors.push_back(*msg);
      });
  ASSERT_TRUE(ros::service::waitForService(kManager + "/load_nodelet", ros::Duration(20.0)));
  ros::WallDuration(0.5).sleep();  // the manager's /rosout publisher connects to this subscriber
  ros::spinOnce();

  const std::string ns = "/" + bad.nodelet + "/";
  ros::param::set(ns + "runway/beacons", beaconList({{0, 15}, {0, -15}, {300, 15}}));
  XmlRpc::XmlRpcValue value = bad.value;
  ros::param::set(ns + bad.key, value);

  nodelet::NodeletLoad load;
  load.request.name = "/" + bad.nodelet;
  load.request.type = "beacon_landing/LandingEstimatorNodelet";
  ASSERT_TRUE(ros::service::call(kManager + "/load_nodelet", load));

  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(10.0);
  auto named = [&] {
    return std::any_of(errors.begin(), errors.end(), [&](const rosgraph_msgs::Log& log) {
      return log.level == rosgraph_msgs::Log::FATAL && log.msg.find(bad.key) != std::string::npos;
    });
  };
  while (!named() && ros::WallTime::now() < deadline) {
    ros::spinOnce();
    ros::WallDuration(0.05).sleep();
  }
  EXPECT_TRUE(named()) << "no FATAL naming " << bad.key << " (" << errors.size() << " errors seen)";

  // Nothing advertised, and the manager still answers.
  ros::master::V_TopicInfo topics;
  ASSERT_TRUE(ros::master::getTopics(topics));
  for (const auto& topic : topics) EXPECT_NE(topic.name.rfind(ns, 0), 0u) << topic.name << " advertised";
  nodelet::NodeletList list;
  ASSERT_TRUE(ros::service::call(kManager + "/list", list)) << "the manager died";
  nodelet::NodeletUnload unload;
  unload.request.name = load.request.name;
  EXPECT_TRUE(ros::service::call(kManager + "/unload_nodelet", unload));
}

INSTANTIATE_TEST_SUITE_P(EachBadParameter, BadParameterTest, ::testing::Range(0, 5));

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_bad_parameters");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
