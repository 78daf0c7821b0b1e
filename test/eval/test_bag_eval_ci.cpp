// End to end through the built executables: simulate config/scenarios/ci_short.yaml, replay it
// with landing_bag_eval and hold its machine-readable report to loose bounds. The real targets
// are issue 4's; these catch a pipeline that stopped working. Paths come from cmake/eval.cmake.
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <sstream>
#include <string>

namespace {

const std::string kOutputDir = BAG_EVAL_CI_OUTPUT_DIR;
const std::string kBag = kOutputDir + "/ci_short.bag";
const std::string kParams = kOutputDir + "/ci_short_params.yaml";

/*! Runs a command, its output into \p log; the exit status. */
int runLogged(const std::string& command, const std::string& log) {
  const int status = std::system((command + " > '" + log + "' 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string readFile(const std::string& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

std::map<std::string, std::string> keyValues(const std::string& report_path) {
  std::map<std::string, std::string> values;
  const std::regex line_pattern("^([a-z0-9_.]+)=(\\S*)$");
  std::istringstream lines(readFile(report_path));
  std::smatch match;
  for (std::string line; std::getline(lines, line);) {
    if (std::regex_match(line, match, line_pattern)) values[match[1]] = match[2];
  }
  return values;
}

double number(const std::map<std::string, std::string>& values, const std::string& key) {
  const auto found = values.find(key);
  if (found == values.end()) {
    ADD_FAILURE() << "the report has no " << key;
    return std::nan("");
  }
  return std::stod(found->second);
}

/*! The simulated bag, made once for all tests. */
class BagEvalCi : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::system(("mkdir -p '" + kOutputDir + "'").c_str());
    const std::string command = std::string("'") + LANDING_SIM_BAG + "' --scenario '" + CI_SCENARIO +
                                "' --seed 3 --output '" + kBag + "' --estimator-params '" + kParams + "'";
    simulator_status_ = runLogged(command, kOutputDir + "/simulator.log");
  }

  void SetUp() override {
    ASSERT_EQ(simulator_status_, 0) << readFile(kOutputDir + "/simulator.log");
  }

  /*! Runs landing_bag_eval on the bag with \p extra options; its exit status. */
  static int evaluate(const std::string& name, const std::string& extra) {
    const std::string command = std::string("'") + LANDING_BAG_EVAL + "' --bag '" + kBag + "' --params '" +
                                kParams + "' --report '" + kOutputDir + "/" + name + ".txt' --csv '" +
                                kOutputDir + "/" + name + ".csv' --quiet " + extra;
    return runLogged(command, kOutputDir + "/" + name + ".log");
  }

  static int simulator_status_;
};
int BagEvalCi::simulator_status_ = -1;

TEST_F(BagEvalCi, ShortLandingMeetsLooseBounds) {
  const std::string output_bag = kOutputDir + "/estimates.bag";
  ASSERT_EQ(evaluate("report", "--output-bag '" + output_bag + "'"), 0) << readFile(kOutputDir + "/report.log");
  const std::map<std::string, std::string> report = keyValues(kOutputDir + "/report.txt");
  const std::string printed = readFile(kOutputDir + "/report.log");

  // Every image became an estimate, and the output bag has them all.
  const double images = number(report, "replay.images");
  EXPECT_GT(images, 100.0);
  EXPECT_EQ(number(report, "replay.images_processed"), images);
  EXPECT_EQ(number(report, "frames.scored"), images);
  rosbag::Bag bag(output_bag);
  rosbag::View poses(bag, rosbag::TopicQuery("/landing_estimator/pose"));
  EXPECT_EQ(static_cast<double>(poses.size()), images);

  EXPECT_EQ(report.at("truth"), "yes");
  EXPECT_EQ(report.at("converged"), "1");
  EXPECT_LT(number(report, "convergence.time_s"), 10.0);
  ASSERT_GT(number(report, "band.100.frames"), 0.0);
  EXPECT_LT(number(report, "band.100.max_position_m"), 5.0);
  EXPECT_LT(number(report, "band.100.max_abs_yaw_deg"), 3.0);
  ASSERT_GT(number(report, "band.10.frames"), 0.0);
  EXPECT_LT(number(report, "band.10.max_position_m"), 1.0);
  EXPECT_GT(number(report, "within_3sigma.all"), 0.5);
  EXPECT_LE(number(report, "lost_episodes"), 1.0);
  if (HasFailure()) std::cerr << "landing_bag_eval printed:\n" << printed;
}

TEST_F(BagEvalCi, RunsWithoutTruth) {
  ASSERT_EQ(evaluate("no_truth", "--truth-topic /no/such/topic"), 0) << readFile(kOutputDir + "/no_truth.log");
  const std::map<std::string, std::string> report = keyValues(kOutputDir + "/no_truth.txt");
  EXPECT_EQ(report.at("truth"), "no");
  EXPECT_EQ(report.count("band.100.frames"), 0u);
  EXPECT_GT(number(report, "frames.estimated"), 100.0);
  EXPECT_NE(readFile(kOutputDir + "/no_truth.log").find("No ground truth"), std::string::npos);
  // The trajectory is still written: header plus one row per estimate.
  std::ifstream csv(kOutputDir + "/no_truth.csv");
  long rows = -1;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(static_cast<double>(rows), number(report, "frames.estimated"));
}

TEST_F(BagEvalCi, RefusesBadArguments) {
  EXPECT_EQ(evaluate("bad_option", "--no-such-option 1"), 1);
  const std::string missing = std::string("'") + LANDING_BAG_EVAL + "' --bag /no/such.bag --params '" + kParams + "'";
  EXPECT_EQ(runLogged(missing, kOutputDir + "/missing_bag.log"), 1);
  EXPECT_NE(readFile(kOutputDir + "/missing_bag.log").find("/no/such.bag"), std::string::npos);
}

}  // namespace
