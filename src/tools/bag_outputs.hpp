#pragma once
/*! \file bag_outputs.hpp
 *  What landing_bag_eval writes: the replay summary (text and key=value), the per-frame CSV, the
 *  report file and the output bag.
 */

#include <string>

#include "bag_replay.hpp"

namespace beacon_landing {
namespace tools {

/*! Output files; an empty path is not written. */
struct OutputPaths {
  std::string csv;
  std::string report;
  std::string bag;
};

/*! Topic of the estimated poses in the output bag (the nodelet's ~pose under its usual name). */
constexpr const char* kEstimatedPoseTopic = "/landing_estimator/pose";

struct ReplaySummary {
  ReplayCounts counts;
  RejectionCounters rejections;
  unsigned long time_jump_resets = 0;
  double wall_time_s = 0.0;

  /*! Span of the played header stamps divided by the wall time of the replay. */
  double realtimeFactor() const;
};

/*! Message counts, real-time factor and every rejection reason with its count, for people. */
std::string renderReplaySummary(const ReplaySummary& summary, const BagTopics& topics);

/*! The same counts as `replay.*=value` lines. */
std::string replayKeyValues(const ReplaySummary& summary);

/*! Writes the CSV (all estimates, truth where it exists), \p report_text and the output bag
 *  (estimates on kEstimatedPoseTopic in \p runway_frame, the truth messages on \p truth_topic).
 *  False with the file and the reason on the first failure. */
bool writeOutputs(const OutputPaths& paths, const ReplayResult& replay, const eval::TruthTrajectory& truth,
                  const std::string& truth_topic, const std::string& runway_frame,
                  const std::string& report_text, std::string* error);

}  // namespace tools
}  // namespace beacon_landing
