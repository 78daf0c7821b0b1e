#pragma once
/*! \file integrity_stats.hpp
 *  How well the integrity monitor's flag and protection levels did against ground truth:
 *  - a missed alarm (misleading information): integrity_ok while the true horizontal error
 *    exceeds the horizontal protection level or the vertical error the vertical one;
 *  - a false alarm: TRACKING, integrity not ok, yet the error lies within both levels;
 *  - availability: the share of TRACKING frames with integrity_ok.
 */

#include <vector>

#include "beacon_landing/eval/trajectory.hpp"

namespace beacon_landing {
namespace eval {

struct IntegrityStats {
  int frames_tracked = 0;        // scored frames in TRACKING
  int frames_integrity_ok = 0;   // of those, integrity_ok
  int missed_alarms = 0;         // integrity_ok and an error beyond its protection level
  int missed_alarms_horizontal = 0;
  int missed_alarms_vertical = 0;
  int false_alarms = 0;          // tracking, not ok, errors within both levels
  int alarms = 0;                // tracking, not ok
  double median_hpl_m = 0.0;     // over the integrity_ok frames
  double median_vpl_m = 0.0;
};

IntegrityStats computeIntegrityStats(const std::vector<ScoredFrame>& scored);

}  // namespace eval
}  // namespace beacon_landing
