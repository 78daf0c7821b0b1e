// landing_bag_eval: replays a bag through the estimator (the nodelet's code path, as fast as the
// machine allows), writes the estimated trajectory and prints the accuracy report against the
// bag's ground truth. Run with --help for the options.
#include <ros/time.h>
#include <rosbag/bag.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <string>

#include "bag_outputs.hpp"
#include "bag_replay.hpp"
#include "beacon_landing/core/geometry.hpp"
#include "beacon_landing/eval/accuracy_report.hpp"
#include "beacon_landing/eval/cramer_rao.hpp"
#include "beacon_landing/params/config_loader.hpp"
#include "beacon_landing/params/yaml_parameter_reader.hpp"
#include "beacon_landing/ros/message_adapters.hpp"

namespace beacon_landing {
namespace tools {
namespace {

constexpr const char* kUsage =
    "Usage: landing_bag_eval --bag BAG --params PARAMS.yaml [options]\n"
    "  Replays BAG through the landing estimator configured by PARAMS.yaml (rosparam-style, as\n"
    "  config/landing_estimator.yaml) and reports its accuracy against the bag's ground truth.\n"
    "Options:\n"
    "  --image-topic T   (default /camera/image_raw)     --info-topic T  (default /camera/camera_info)\n"
    "  --imu-topic T     (default /imu/data)             --range-topic T (default /altimeter)\n"
    "  --mag-topic T     (default /magnetometer)         --truth-topic T (default /ground_truth/pose,\n"
    "                    geometry_msgs/PoseStamped of the base frame in the runway frame)\n"
    "  --csv FILE        per-frame estimates, truth and errors (see eval/frame_csv.hpp)\n"
    "  --report FILE     the report as printed, followed by its key=value lines\n"
    "  --output-bag FILE estimates on /landing_estimator/pose and the truth\n"
    "  --reorder-s S     messages stamped up to S seconds before they were recorded are still\n"
    "                    played in stamp order (default 0.5)\n"
    "  --quiet           no per-message log lines (rejections, notices); the report is printed\n"
    "Cramer-Rao bound per frame (eval/cramer_rao.hpp), from the truth pose, the camera_info and the\n"
    "camera's tf of that frame:\n"
    "  --centroid-sigma-px S  detector centroid noise per axis (default 0.08, measured on the\n"
    "                    simulator's default scenario by test/eval/test_centroid_noise.cpp)\n"
    "  --attitude-prior-deg D roll/pitch prior sigma (default: the params' filter/attitude_sigma_deg;\n"
    "                    0: attitude known, inf: free)\n"
    "  --bound-beacons M detected (default): beacons in front, inside the image and with a detection\n"
    "                    within 3 px of their true projection (dead or undetectable beacons are not\n"
    "                    visible); all: every beacon in front and inside the image; none: no bound\n";

/*! Rejections print their first few occurrences per reason, then stay quiet until the summary. */
class RateLimitedLog {
 public:
  explicit RateLimitedLog(bool quiet) : quiet_(quiet) {}

  void rejection(const std::string& input, const std::string& reason) {
    // The detail in parentheses varies per message; the reason before it is the key.
    const std::string key = input + ": " + reason.substr(0, reason.find(" ("));
    const unsigned long seen = ++seen_[key];
    if (quiet_ || seen > kPrintedPerReason) return;
    std::cerr << "landing_bag_eval: rejected " << input << ": " << reason
              << (seen == kPrintedPerReason ? "  [further ones only counted]" : "") << '\n';
  }

  void notice(const std::string& input, const std::string& text) const {
    if (!quiet_) std::cerr << "landing_bag_eval: " << input << ": " << text << '\n';
  }

 private:
  static constexpr unsigned long kPrintedPerReason = 3;
  const bool quiet_;
  std::map<std::string, unsigned long> seen_;
};

struct ToolOptions {
  std::string bag_path;
  std::string params_path;
  BagTopics topics;
  OutputPaths outputs;
  double reorder_window_s = 0.5;
  bool quiet = false;
  double centroid_sigma_px = eval::kMeasuredCentroidSigmaPx;
  std::optional<double> attitude_prior_deg;  // empty: the params' filter/attitude_sigma_deg
  std::string bound_beacons = "detected";
};

/*! A number option's value, or false for text that is not a number (inf is one). */
bool parseNumber(const std::string& value, double* number) {
  try {
    size_t used = 0;
    *number = std::stod(value, &used);
    return used == value.size() && !std::isnan(*number);
  } catch (const std::exception&) {
    return false;
  }
}

/*! False with a message for an unknown option, a missing value or a missing required option. */
bool parseOptions(int argc, char** argv, ToolOptions* options, std::string* error) {
  const std::map<std::string, std::string*> text_options = {
      {"--bag", &options->bag_path},
      {"--params", &options->params_path},
      {"--image-topic", &options->topics.image},
      {"--info-topic", &options->topics.info},
      {"--imu-topic", &options->topics.imu},
      {"--range-topic", &options->topics.range},
      {"--mag-topic", &options->topics.magnetometer},
      {"--truth-topic", &options->topics.truth},
      {"--csv", &options->outputs.csv},
      {"--report", &options->outputs.report},
      {"--output-bag", &options->outputs.bag},
      {"--bound-beacons", &options->bound_beacons},
  };
  for (int i = 1; i < argc; ++i) {
    const std::string option = argv[i];
    if (option == "--help" || option == "-h") {
      error->clear();
      return false;
    }
    if (option == "--quiet") {
      options->quiet = true;
      continue;
    }
    if (i + 1 >= argc) {
      *error = option + " needs a value (or is unknown)";
      return false;
    }
    const std::string value = argv[++i];
    const auto text_option = text_options.find(option);
    if (text_option != text_options.end()) {
      *text_option->second = value;
    } else if (option == "--reorder-s") {
      try {
        options->reorder_window_s = std::stod(value);
      } catch (const std::exception&) {
        options->reorder_window_s = -1.0;
      }
      if (!(options->reorder_window_s >= 0.0 && std::isfinite(options->reorder_window_s))) {
        *error = "--reorder-s needs a number of seconds >= 0, not '" + value + "'";
        return false;
      }
    } else if (option == "--centroid-sigma-px") {
      if (!parseNumber(value, &options->centroid_sigma_px) || !(options->centroid_sigma_px > 0.0) ||
          !std::isfinite(options->centroid_sigma_px)) {
        *error = "--centroid-sigma-px needs a number of pixels > 0, not '" + value + "'";
        return false;
      }
    } else if (option == "--attitude-prior-deg") {
      double prior = 0.0;
      if (!parseNumber(value, &prior) || prior < 0.0) {
        *error = "--attitude-prior-deg needs degrees >= 0 (or inf), not '" + value + "'";
        return false;
      }
      options->attitude_prior_deg = prior;
    } else {
      *error = "unknown option " + option;
      return false;
    }
  }
  if (options->bound_beacons != "detected" && options->bound_beacons != "all" && options->bound_beacons != "none") {
    *error = "--bound-beacons is detected, all or none, not '" + options->bound_beacons + "'";
    return false;
  }
  if (options->bag_path.empty() || options->params_path.empty()) {
    *error = "--bag and --params are required";
    return false;
  }
  return true;
}

bool loadParameters(const std::string& path, EstimatorConfig* config, PipelineOptions* pipeline,
                    std::string* error) {
  YamlParameterReader reader;
  return YamlParameterReader::fromFile(path, &reader, error) && loadEstimatorConfig(reader, config, error) &&
         loadPipelineOptions(reader, pipeline, error);
}

eval::TruthTrajectory truthTrajectory(const std::vector<geometry_msgs::PoseStamped>& poses,
                                      const std::string& runway_frame) {
  std::vector<eval::TruthSample> samples;
  bool warned = false;
  for (const geometry_msgs::PoseStamped& pose : poses) {
    if (!warned && normalizedFrameId(pose.header.frame_id) != runway_frame) {
      std::cerr << "landing_bag_eval: warning: truth is in frame '" << pose.header.frame_id
                << "', the estimator's runway frame is '" << runway_frame << "'; compared as they are\n";
      warned = true;
    }
    eval::TruthSample sample;
    sample.stamp = pose.header.stamp.toSec();
    sample.position = Eigen::Vector3d(pose.pose.position.x, pose.pose.position.y, pose.pose.position.z);
    sample.orientation = Eigen::Quaterniond(pose.pose.orientation.w, pose.pose.orientation.x,
                                            pose.pose.orientation.y, pose.pose.orientation.z);
    samples.push_back(sample);
  }
  return eval::TruthTrajectory(std::move(samples));
}

/*! Fills each frame's count of beacons detected near their true projection (the start of the
 *  convergence clock) and its Cramer-Rao bound, from the truth at its stamp and the estimator's
 *  camera. */
class BoundHook {
 public:
  BoundHook(const ToolOptions& options, const EstimatorConfig& config, const eval::TruthTrajectory& truth)
      : truth_(truth),
        only_detected_(options.bound_beacons == "detected"),
        compute_bound_(options.bound_beacons != "none") {
    bound_options_.centroid_sigma_px = options.centroid_sigma_px;
    const double prior_deg = options.attitude_prior_deg ? *options.attitude_prior_deg : config.filter.attitude_sigma_deg;
    bound_options_.attitude_prior_sigma_rad = degToRad(prior_deg);
    for (const Eigen::Vector2d& b : config.runway.beacons) layout_.emplace_back(b.x(), b.y(), 0.0);
  }

  void operator()(const EstimatorPipeline& pipeline, eval::EstimateSample* estimate) {
    const LandingEstimator& estimator = pipeline.estimator();
    if (!estimator.hasCamera()) return;
    const std::optional<eval::TruthSample> truth = truth_.at(estimate->result.stamp);
    if (!truth) return;
    const CameraModel& camera = estimator.camera();
    const Eigen::Isometry3d& base_to_camera = estimator.baseToCamera();
    Eigen::Isometry3d runway_from_base = Eigen::Isometry3d::Identity();
    runway_from_base.linear() = truth->orientation.normalized().toRotationMatrix();
    runway_from_base.translation() = truth->position;
    const Eigen::Isometry3d camera_from_runway = (runway_from_base * base_to_camera).inverse();
    seen_.clear();
    for (const Eigen::Vector3d& beacon : layout_) {
      const Eigen::Vector3d p = camera_from_runway * beacon;
      if (p.z() <= 1e-3) continue;
      const Eigen::Vector2d pixel = camera.projectToPixel(p);
      for (const Detection& d : estimator.lastDetections()) {
        if ((Eigen::Vector2d(d.u, d.v) - pixel).squaredNorm() <= kDetectedRadiusPx * kDetectedRadiusPx) {
          seen_.push_back(beacon);
          break;
        }
      }
    }
    estimate->detected_beacons = static_cast<int>(seen_.size());
    if (!compute_bound_) return;
    estimate->position_bound_m = eval::cramerRaoBound(camera, base_to_camera, truth->position, truth->orientation,
                                                      only_detected_ ? seen_ : layout_, bound_options_)
                                     .position_m;
  }

 private:
  static constexpr double kDetectedRadiusPx = 3.0;
  const eval::TruthTrajectory& truth_;
  const bool only_detected_;
  const bool compute_bound_;
  eval::CramerRaoOptions bound_options_;
  std::vector<Eigen::Vector3d> layout_;
  std::vector<Eigen::Vector3d> seen_;
};

int run(const ToolOptions& options) {
  EstimatorConfig config;
  PipelineOptions pipeline_options;
  std::string error;
  if (!loadParameters(options.params_path, &config, &pipeline_options, &error)) {
    std::cerr << "landing_bag_eval: " << options.params_path << ": " << error << '\n';
    return 1;
  }

  rosbag::Bag bag;
  try {
    bag.open(options.bag_path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    std::cerr << "landing_bag_eval: cannot read " << options.bag_path << ": " << e.what() << '\n';
    return 1;
  }

  unsigned long transforms = 0;
  const std::shared_ptr<tf2::BufferCore> tf = loadTransforms(bag, &transforms);
  RateLimitedLog log(options.quiet);
  EstimatorPipeline pipeline(config, pipeline_options, tf,
                             [&log](const std::string& input, const std::string& reason) {
                               log.rejection(input, reason);
                             });
  pipeline.setNoticeHandler(
      [&log](const std::string& input, const std::string& text) { log.notice(input, text); });

  // The truth first, so that each frame's bound is computed while the estimator holds its camera.
  const eval::TruthTrajectory truth =
      truthTrajectory(readTruth(bag, options.topics.truth), pipeline_options.runway_frame);
  const FrameHook on_frame = BoundHook(options, config, truth);

  const auto wall_start = std::chrono::steady_clock::now();
  ReplayResult replay = replayBag(bag, options.topics, options.reorder_window_s, &pipeline, on_frame);
  const double wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  replay.counts.transforms = transforms;
  const eval::AccuracyReport report = eval::computeAccuracyReport(replay.estimates, truth);
  const ReplaySummary summary{replay.counts, pipeline.rejections(), pipeline.timeJumpResets(), wall_time_s};

  const std::string text = eval::renderTable(report) + renderReplaySummary(summary, options.topics);
  std::cout << text << std::flush;
  if (!writeOutputs(options.outputs, replay, truth, options.topics.truth, pipeline_options.runway_frame,
                    text + "\n# key=value\n" + eval::renderKeyValues(report) + replayKeyValues(summary),
                    &error)) {
    std::cerr << "landing_bag_eval: " << error << '\n';
    return 1;
  }
  if (replay.estimates.empty()) {
    std::cerr << "landing_bag_eval: no image produced an estimate (see the rejections above)\n";
    return 2;
  }
  return 0;
}

}  // namespace
}  // namespace tools
}  // namespace beacon_landing

int main(int argc, char** argv) {
  beacon_landing::tools::ToolOptions options;
  std::string error;
  if (!beacon_landing::tools::parseOptions(argc, argv, &options, &error)) {
    if (!error.empty()) std::cerr << "landing_bag_eval: " << error << "\n\n";
    std::cerr << beacon_landing::tools::kUsage;
    return error.empty() ? 0 : 1;
  }
  ros::Time::init();
  return beacon_landing::tools::run(options);
}
