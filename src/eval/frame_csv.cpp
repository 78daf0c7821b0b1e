#include "beacon_landing/eval/frame_csv.hpp"

#include <initializer_list>
#include <iomanip>

#include "beacon_landing/core/geometry.hpp"

namespace beacon_landing {
namespace eval {
namespace {

constexpr const char* kHeader =
    "stamp,state,x,y,z,roll_deg,pitch_deg,yaw_deg,var_x,var_y,var_z,var_roll,var_pitch,var_yaw,"
    "ess,visible,matched,reseeded,processing_ms,distance_m,position_bound_m,"
    "true_x,true_y,true_z,true_roll_deg,true_pitch_deg,true_yaw_deg,true_distance_m,"
    "err_x,err_y,err_z,err_3d,err_roll_deg,err_pitch_deg,err_yaw_deg,"
    "integrity_ok,integrity_verdict,hpl_m,vpl_m,chi_square,chi_square_threshold,matched_fraction,"
    "alias_probability,refinement_outliers";
constexpr int kTruthAndErrorColumns = 14;

void writeCells(std::ostream& out, std::initializer_list<double> values) {
  for (double value : values) out << ',' << value;
}

/*! Roll, pitch, yaw of \p orientation in degrees. */
void writeEulerDegrees(std::ostream& out, const Eigen::Quaterniond& orientation) {
  const YawPitchRoll euler = yawPitchRollFromRotation(orientation.normalized().toRotationMatrix());
  writeCells(out, {radToDeg(euler.roll), radToDeg(euler.pitch), radToDeg(euler.yaw)});
}

}  // namespace

void writeFrameCsv(std::ostream& out, const std::vector<EstimateSample>& estimates,
                   const TruthTrajectory& truth) {
  const std::ios_base::fmtflags saved_flags = out.flags();
  const std::streamsize saved_precision = out.precision();
  out << std::setprecision(9) << kHeader << '\n';
  for (const EstimateSample& estimate : estimates) {
    const FrameResult& result = estimate.result;
    out << std::fixed << std::setprecision(6) << result.stamp << std::defaultfloat << std::setprecision(9)
        << ',' << toString(result.state);
    writeCells(out, {result.pose.position.x(), result.pose.position.y(), result.pose.position.z()});
    writeEulerDegrees(out, result.pose.orientation);
    for (int i = 0; i < 6; ++i) out << ',' << result.pose.covariance(i, i);
    out << ',' << result.effective_sample_size << ',' << result.visible_beacons << ','
        << result.matched_beacons << ',' << (result.reseeded ? 1 : 0) << ',' << result.processing_time_ms
        << ',' << result.distance_to_landing_point_m << ',';
    if (estimate.position_bound_m) out << *estimate.position_bound_m;

    if (const std::optional<FrameError> error = scoreFrame(estimate, truth)) {
      const Eigen::Vector3d& true_position = error->truth.position;
      writeCells(out, {true_position.x(), true_position.y(), true_position.z()});
      writeEulerDegrees(out, error->truth.orientation);
      const Eigen::Vector3d& position_error = error->position_error_m;
      writeCells(out, {error->true_distance_m, position_error.x(), position_error.y(), position_error.z(),
                       position_error.norm(), radToDeg(error->attitude_error_rad.x()),
                       radToDeg(error->attitude_error_rad.y()), radToDeg(error->attitude_error_rad.z())});
    } else {
      out << std::string(kTruthAndErrorColumns, ',');
    }
    const IntegrityResult& integrity = result.integrity;
    out << ',' << (integrity.integrity_ok ? 1 : 0) << ',' << toString(integrity.verdict);
    writeCells(out, {integrity.horizontal_protection_level_m, integrity.vertical_protection_level_m,
                     integrity.chi_square, integrity.chi_square_threshold, integrity.matched_fraction,
                     result.alias_probability});
    out << ',' << result.refinement_outliers;
    out << '\n';
  }
  out.flags(saved_flags);
  out.precision(saved_precision);
}

}  // namespace eval
}  // namespace beacon_landing
