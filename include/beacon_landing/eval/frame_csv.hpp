#pragma once
/*! \file frame_csv.hpp
 *  The per-frame CSV of a run, one row per estimate, read by scripts/plot_landing.py.
 *
 *  Columns: stamp, state (INITIALIZING/TRACKING/LOST), x y z [m], roll_deg pitch_deg yaw_deg,
 *  var_x var_y var_z [m^2] var_roll var_pitch var_yaw [rad^2] (covariance diagonal), ess, visible,
 *  matched, reseeded (0/1), processing_ms, distance_m (estimated distance to the landing point),
 *  position_bound_m (Cramer-Rao bound, empty until computed), then the truth interpolated at the
 *  stamp: true_x true_y true_z true_roll_deg true_pitch_deg true_yaw_deg true_distance_m, and the
 *  errors (estimate - truth): err_x err_y err_z err_3d err_roll_deg err_pitch_deg err_yaw_deg.
 *  Truth and error cells are empty for a frame outside the truth's time span. Last, the integrity
 *  monitor's output: integrity_ok (0/1), integrity_verdict, hpl_m vpl_m (protection levels),
 *  chi_square chi_square_threshold (residual test), matched_fraction, alias_probability (the
 *  posterior mass of the layout's aliases, alias_monitor.hpp), and refinement_outliers (lights
 *  the refinement left out as not their beacon's, pose_refiner.hpp).
 */

#include <ostream>
#include <vector>

#include "beacon_landing/eval/trajectory.hpp"

namespace beacon_landing {
namespace eval {

/*! Writes the header and one row per estimate, in the given order. */
void writeFrameCsv(std::ostream& out, const std::vector<EstimateSample>& estimates,
                   const TruthTrajectory& truth);

}  // namespace eval
}  // namespace beacon_landing
