#include "beacon_landing/eval/integrity_stats.hpp"

#include "beacon_landing/eval/accuracy_report.hpp"

namespace beacon_landing {
namespace eval {

IntegrityStats computeIntegrityStats(const std::vector<ScoredFrame>& scored) {
  IntegrityStats stats;
  std::vector<double> hpl, vpl;
  for (const ScoredFrame& frame : scored) {
    const FrameResult& result = frame.estimate.result;
    if (result.state != EstimatorState::kTracking) continue;
    ++stats.frames_tracked;
    const IntegrityResult& integrity = result.integrity;
    // A NaN error is beyond any level.
    const bool horizontal_exceeded = !(frame.error.horizontalError() <= integrity.horizontal_protection_level_m);
    const bool vertical_exceeded = !(frame.error.verticalError() <= integrity.vertical_protection_level_m);
    if (integrity.integrity_ok) {
      ++stats.frames_integrity_ok;
      hpl.push_back(integrity.horizontal_protection_level_m);
      vpl.push_back(integrity.vertical_protection_level_m);
      stats.missed_alarms_horizontal += horizontal_exceeded;
      stats.missed_alarms_vertical += vertical_exceeded;
      stats.missed_alarms += horizontal_exceeded || vertical_exceeded;
    } else {
      ++stats.alarms;
      stats.false_alarms += !horizontal_exceeded && !vertical_exceeded;
    }
  }
  stats.median_hpl_m = quantile(hpl, 0.5);
  stats.median_vpl_m = quantile(vpl, 0.5);
  return stats;
}

}  // namespace eval
}  // namespace beacon_landing
