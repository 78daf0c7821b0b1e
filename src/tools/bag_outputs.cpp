#include "bag_outputs.hpp"

#include <rosbag/bag.h>

#include <fstream>
#include <sstream>

#include "beacon_landing/eval/frame_csv.hpp"
#include "beacon_landing/ros/output_messages.hpp"

namespace beacon_landing {
namespace tools {
namespace {

/*! "input: reason: count" lines, indented. */
std::string reasonLines(const std::map<std::string, unsigned long>& by_reason) {
  std::ostringstream text;
  for (const auto& [reason, count] : by_reason) text << "  " << reason << ": " << count << '\n';
  return text.str();
}

unsigned long total(const std::map<std::string, unsigned long>& by_reason) {
  unsigned long sum = 0;
  for (const auto& entry : by_reason) sum += entry.second;
  return sum;
}

bool writeTextFile(const std::string& path, const std::string& text, std::string* error) {
  std::ofstream file(path);
  file << text;
  file.close();
  if (!file) *error = "cannot write " + path;
  return static_cast<bool>(file);
}

bool writeCsv(const std::string& path, const ReplayResult& replay, const eval::TruthTrajectory& truth,
              std::string* error) {
  std::ofstream file(path);
  eval::writeFrameCsv(file, replay.estimates, truth);
  file.close();
  if (!file) *error = "cannot write " + path;
  return static_cast<bool>(file);
}

bool writeBag(const std::string& path, const ReplayResult& replay, const std::string& truth_topic,
              const std::string& runway_frame, std::string* error) {
  try {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    for (const eval::EstimateSample& estimate : replay.estimates) {
      std_msgs::Header header;
      header.stamp.fromSec(estimate.result.stamp);
      header.frame_id = runway_frame;
      bag.write(kEstimatedPoseTopic, header.stamp, toPoseMessage(estimate.result, header));
    }
    for (const geometry_msgs::PoseStamped& pose : replay.truth) {
      bag.write(truth_topic, pose.header.stamp, pose);
    }
    return true;
  } catch (const std::exception& e) {
    *error = "cannot write " + path + ": " + e.what();
    return false;
  }
}

}  // namespace

double ReplaySummary::realtimeFactor() const {
  const double bag_duration_s = counts.last_stamp - counts.first_stamp;
  return wall_time_s > 0.0 ? bag_duration_s / wall_time_s : 0.0;
}

std::string renderReplaySummary(const ReplaySummary& summary, const BagTopics& topics) {
  const ReplayCounts& counts = summary.counts;
  std::ostringstream text;
  text.setf(std::ios::fixed);
  text.precision(1);
  text << "Replay: " << counts.images << " images on " << topics.image << " (" << counts.images_processed
       << " estimated, " << counts.images_without_info << " without a camera_info of their stamp on "
       << topics.info << "), " << counts.imu << " IMU, " << counts.ranges << " altimeter, "
       << counts.magnetic_fields << " magnetometer, " << counts.truth_poses << " truth poses, "
       << counts.transforms << " transforms\n";
  if (counts.messages_of_wrong_type > 0) {
    text << "  " << counts.messages_of_wrong_type << " messages on these topics had an unexpected type\n";
  }
  text << "Bag time " << counts.last_stamp - counts.first_stamp << " s replayed in " << summary.wall_time_s
       << " s: real-time factor " << summary.realtimeFactor() << "x\n";
  if (summary.time_jump_resets > 0) {
    text << "Estimator reset by time jumps: " << summary.time_jump_resets << '\n';
  }
  text << "Rejected messages: " << summary.rejections.total << '\n'
       << reasonLines(summary.rejections.by_reason);
  if (!summary.rejections.ignored_by_reason.empty()) {
    text << "Ignored (no measurement by definition): " << total(summary.rejections.ignored_by_reason) << '\n'
         << reasonLines(summary.rejections.ignored_by_reason);
  }
  return text.str();
}

std::string replayKeyValues(const ReplaySummary& summary) {
  const ReplayCounts& counts = summary.counts;
  std::ostringstream text;
  text.precision(9);
  text << "replay.images=" << counts.images << '\n'
       << "replay.images_processed=" << counts.images_processed << '\n'
       << "replay.images_without_info=" << counts.images_without_info << '\n'
       << "replay.camera_infos=" << counts.camera_infos << '\n'
       << "replay.imu=" << counts.imu << '\n'
       << "replay.ranges=" << counts.ranges << '\n'
       << "replay.magnetic_fields=" << counts.magnetic_fields << '\n'
       << "replay.truth_poses=" << counts.truth_poses << '\n'
       << "replay.transforms=" << counts.transforms << '\n'
       << "replay.messages_of_wrong_type=" << counts.messages_of_wrong_type << '\n'
       << "replay.rejections=" << summary.rejections.total << '\n'
       << "replay.ignored=" << total(summary.rejections.ignored_by_reason) << '\n'
       << "replay.time_jump_resets=" << summary.time_jump_resets << '\n'
       << "replay.bag_duration_s=" << counts.last_stamp - counts.first_stamp << '\n'
       << "replay.wall_time_s=" << summary.wall_time_s << '\n'
       << "replay.realtime_factor=" << summary.realtimeFactor() << '\n';
  return text.str();
}

bool writeOutputs(const OutputPaths& paths, const ReplayResult& replay, const eval::TruthTrajectory& truth,
                  const std::string& truth_topic, const std::string& runway_frame,
                  const std::string& report_text, std::string* error) {
  return (paths.csv.empty() || writeCsv(paths.csv, replay, truth, error)) &&
         (paths.report.empty() || writeTextFile(paths.report, report_text, error)) &&
         (paths.bag.empty() || writeBag(paths.bag, replay, truth_topic, runway_frame, error));
}

}  // namespace tools
}  // namespace beacon_landing
