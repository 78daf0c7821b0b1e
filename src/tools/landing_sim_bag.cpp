/*! \file landing_sim_bag.cpp
 *  Writes one simulated landing to a bag:
 *    landing_sim_bag --scenario FILE [--seed N] --output BAG [--estimator-params YAML]
 *                    [--max-duration S] [--exposure-params YAML]
 *  Stamps start at SimulationRun::kEpochS, so a scenario and seed give the same bag bit for bit.
 *  --exposure-params closes the exposure loop: the estimator (with the scenario's generated
 *  parameters) and the exposure law (the exposure/ keys of YAML, e.g. config/landing_estimator.yaml)
 *  run on every frame and set the exposure of the next, as the nodelet and landing_sim_node do
 *  live; the commands are written to /landing_estimator/exposure_command.
 */

#include <rosbag/bag.h>
#include <std_msgs/Float64.h>

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

#include "beacon_landing/params/config_loader.hpp"
#include "beacon_landing/params/yaml_parameter_reader.hpp"
#include "beacon_landing/sim/closed_loop_exposure.hpp"
#include "beacon_landing/sim/estimator_params.hpp"
#include "beacon_landing/sim/ros_messages.hpp"
#include "beacon_landing/sim/scenario.hpp"
#include "beacon_landing/sim/simulation_run.hpp"

namespace beacon_landing {
namespace sim {
namespace {

class BagSink : public SimulationSink {
 public:
  explicit BagSink(rosbag::Bag* bag) : bag_(bag) {}

  void onStaticTransforms(double stamp, const std::vector<StaticTransform>& transforms) override {
    bag_->write("/tf_static", ros::Time(stamp), toStaticTransformMessage(ros::Time(stamp), transforms));
  }
  void onImage(double stamp, const cv::Mat& image, const CameraModel& camera) override {
    bag_->write("/camera/image_raw", ros::Time(stamp), toImageMessage(ros::Time(stamp), image));
    bag_->write("/camera/camera_info", ros::Time(stamp), toCameraInfoMessage(ros::Time(stamp), camera));
    ++images_;
  }
  void onImu(double stamp, const ImuReading& reading) override {
    bag_->write("/imu/data", ros::Time(stamp), toImuMessage(ros::Time(stamp), reading));
  }
  void onRange(double stamp, const RangeReading& reading) override {
    bag_->write("/altimeter", ros::Time(stamp), toRangeMessage(ros::Time(stamp), reading));
  }
  void onMagneticField(double stamp, const MagneticReading& reading) override {
    bag_->write("/magnetometer", ros::Time(stamp), toMagneticFieldMessage(ros::Time(stamp), reading));
  }
  void onGroundTruth(double stamp, const TrajectoryState& truth) override {
    bag_->write("/ground_truth/pose", ros::Time(stamp), toGroundTruthMessage(ros::Time(stamp), truth));
  }

  int images() const { return images_; }

 private:
  rosbag::Bag* bag_;
  int images_ = 0;
};

/*! Writes the exposure commands of a closed loop (when there is one) beside the frames. */
class ExposureCommandSink : public BagSink {
 public:
  explicit ExposureCommandSink(rosbag::Bag* bag) : BagSink(bag), bag_(bag) {}
  void setLoop(const ClosedLoopExposure* loop) { loop_ = loop; }
  void onImage(double stamp, const cv::Mat& image, const CameraModel& camera) override {
    BagSink::onImage(stamp, image, camera);
    if (!loop_) return;
    std_msgs::Float64 command;
    command.data = loop_->controller().command();
    bag_->write("/landing_estimator/exposure_command", ros::Time(stamp), command);
  }

 private:
  rosbag::Bag* bag_;
  const ClosedLoopExposure* loop_ = nullptr;
};

/*! The estimator's parameters as generated for the scenario, the exposure law's from a file. */
bool loadLoopConfigs(const Scenario& scenario, const SimulationRun& run, std::uint64_t seed,
                     const std::string& exposure_params, EstimatorConfig* estimator, ExposureConfig* exposure,
                     std::string* error) {
  YamlParameterReader generated, given;
  return YamlParameterReader::fromString(estimatorParametersYaml(scenario, run.trajectory(), seed), "generated",
                                         &generated, error) &&
         loadEstimatorConfig(generated, estimator, error) &&
         YamlParameterReader::fromFile(exposure_params, &given, error) && loadExposureConfig(given, exposure, error);
}

struct Options {
  std::string scenario, output, estimator_params, exposure_params;
  std::uint64_t seed = 1;
  double max_duration_s = 0.0;
};

int usage(const std::string& problem) {
  std::cerr << "landing_sim_bag: " << problem << "\n"
            << "usage: landing_sim_bag --scenario FILE [--seed N] --output BAG "
               "[--estimator-params YAML] [--max-duration S] [--exposure-params YAML]\n";
  return 2;
}

bool parseNumber(const std::string& text, double* value) {
  char* end = nullptr;
  *value = std::strtod(text.c_str(), &end);
  return !text.empty() && *end == '\0';
}

}  // namespace
}  // namespace sim
}  // namespace beacon_landing

int main(int argc, char** argv) {
  using namespace beacon_landing::sim;
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) return usage(arg + " needs a value");
    const std::string value = argv[++i];
    double number = 0.0;
    if (arg == "--scenario") {
      options.scenario = value;
    } else if (arg == "--output") {
      options.output = value;
    } else if (arg == "--estimator-params") {
      options.estimator_params = value;
    } else if (arg == "--exposure-params") {
      options.exposure_params = value;
    } else if (arg == "--seed") {
      if (!parseNumber(value, &number) || number < 0 || number != static_cast<double>(static_cast<std::uint64_t>(number))) {
        return usage("--seed must be a non-negative integer");
      }
      options.seed = static_cast<std::uint64_t>(number);
    } else if (arg == "--max-duration") {
      if (!parseNumber(value, &number) || number <= 0.0) return usage("--max-duration must be a positive number of seconds");
      options.max_duration_s = number;
    } else {
      return usage("unknown option " + arg);
    }
  }
  if (options.scenario.empty() || options.output.empty()) return usage("--scenario and --output are required");

  Scenario scenario;
  std::string error;
  if (!loadScenario(options.scenario, &scenario, &error)) {
    std::cerr << "landing_sim_bag: " << error << "\n";
    return 1;
  }
  std::unique_ptr<SimulationRun> run = SimulationRun::create(scenario, options.seed, &error);
  if (!run) {
    std::cerr << "landing_sim_bag: " << options.scenario << ": " << error << "\n";
    return 1;
  }
  if (!options.estimator_params.empty()) {
    std::ofstream params(options.estimator_params);
    params << estimatorParametersYaml(scenario, run->trajectory(), options.seed);
    if (!params) {
      std::cerr << "landing_sim_bag: cannot write " << options.estimator_params << "\n";
      return 1;
    }
  }
  try {
    rosbag::Bag bag(options.output, rosbag::bagmode::Write);
    ExposureCommandSink sink(&bag);
    if (options.exposure_params.empty()) {
      run->run(&sink, options.max_duration_s);
    } else {
      beacon_landing::EstimatorConfig estimator_config;
      beacon_landing::ExposureConfig exposure_config;
      if (!loadLoopConfigs(scenario, *run, options.seed, options.exposure_params, &estimator_config,
                           &exposure_config, &error)) {
        std::cerr << "landing_sim_bag: " << error << "\n";
        return 1;
      }
      ClosedLoopExposure loop(run.get(), estimator_config, exposure_config, &sink);
      sink.setLoop(&loop);
      run->run(&loop, options.max_duration_s);
      if (!loop.ok()) std::cerr << "landing_sim_bag: the exposure loop did not run: " << loop.error() << "\n";
    }
    bag.close();
    std::cout << "landing_sim_bag: wrote " << sink.images() << " images of scenario '" << scenario.name
              << "' (seed " << options.seed << ") to " << options.output << "\n";
  } catch (const rosbag::BagException& e) {
    std::cerr << "landing_sim_bag: " << options.output << ": " << e.what() << "\n";
    return 1;
  }
  return 0;
}
