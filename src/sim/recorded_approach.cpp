#include "beacon_landing/sim/recorded_approach.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include "beacon_landing/core/geometry.hpp"

namespace beacon_landing {
namespace sim {

namespace {

constexpr double kTouchdownBandM = 1.0;
constexpr double kCourseWindowS = 10.0;

struct Row {
  double t;
  Eigen::Vector3d position_enu;
  Eigen::Matrix3d rotation_enu_flu;
};

/*! Aviation attitude (FRD body in NED) as the rotation of an FLU body in ENU. */
Eigen::Matrix3d enuFromAviationAttitude(double roll_deg, double pitch_deg, double yaw_deg) {
  Eigen::Matrix3d ned_to_enu;
  ned_to_enu << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  const Eigen::Matrix3d flu_to_frd = Eigen::Vector3d(1, -1, -1).asDiagonal();
  return ned_to_enu *
         rotationFromYawPitchRoll(degToRad(yaw_deg), degToRad(pitch_deg), degToRad(roll_deg)) *
         flu_to_frd;
}

bool readRows(const std::string& path, double start_s, std::vector<Row>* rows, std::string* error) {
  std::ifstream file(path);
  if (!file) {
    *error = "approach/recorded_csv: cannot read '" + path + "'";
    return false;
  }
  std::string line;
  std::getline(file, line);
  std::map<std::string, size_t> column;
  {
    std::stringstream header(line);
    std::string name;
    for (size_t i = 0; std::getline(header, name, ','); ++i) column[name] = i;
  }
  const char* needed[] = {"t_s", "pn_m", "pe_m", "pd_m", "roll_deg", "pitch_deg", "yaw_deg"};
  for (const char* name : needed) {
    if (!column.count(name)) {
      *error = "approach/recorded_csv: '" + path + "' has no column " + name;
      return false;
    }
  }
  while (std::getline(file, line)) {
    std::vector<double> values;
    std::stringstream fields(line);
    std::string field;
    while (std::getline(fields, field, ',')) values.push_back(std::strtod(field.c_str(), nullptr));
    if (values.size() < column.size()) continue;
    auto get = [&](const char* name) { return values[column[name]]; };
    if (get("t_s") < start_s || (!rows->empty() && get("t_s") <= rows->back().t)) continue;
    rows->push_back({get("t_s"), Eigen::Vector3d(get("pe_m"), get("pn_m"), -get("pd_m")),
                     enuFromAviationAttitude(get("roll_deg"), get("pitch_deg"), get("yaw_deg"))});
  }
  if (rows->size() < 10) {
    *error = "approach/recorded_csv: '" + path + "' has fewer than 10 rows after recorded_start_s";
    return false;
  }
  return true;
}

}  // namespace

bool loadRecordedApproach(const Scenario& scenario, Trajectory* trajectory, std::string* error) {
  std::vector<Row> rows;
  if (!readRows(scenario.approach.recorded_csv, scenario.approach.recorded_start_s, &rows, error)) return false;

  double lowest = rows.front().position_enu.z();
  for (const Row& r : rows) lowest = std::min(lowest, r.position_enu.z());
  const auto touchdown = std::find_if(rows.begin(), rows.end(), [&](const Row& r) {
    return r.position_enu.z() < lowest + kTouchdownBandM;
  });
  const auto course_start = std::find_if(rows.begin(), rows.end(), [&](const Row& r) {
    return r.t >= touchdown->t - kCourseWindowS;
  });
  if (touchdown == rows.begin() || course_start == touchdown) {
    *error = "approach/recorded_csv: the replay starts at touchdown; lower recorded_start_s";
    return false;
  }
  const Eigen::Vector3d course = touchdown->position_enu - course_start->position_enu;
  const double course_enu_yaw = std::atan2(course.y(), course.x());
  const Eigen::Matrix3d runway_from_enu =
      Eigen::AngleAxisd(-course_enu_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();

  const double ground_height = scenario.approach.ground_height_m;
  std::vector<TrajectoryKnot> knots;
  for (auto it = rows.begin(); it != rows.end(); ++it) {
    TrajectoryKnot knot;
    knot.t = it->t - rows.front().t;
    knot.position = runway_from_enu * (it->position_enu - touchdown->position_enu);
    // Before touchdown the EKF height, never below the wheels; after it, on the runway.
    knot.position.z() = it < touchdown ? std::max(0.0, knot.position.z()) + ground_height : ground_height;
    knot.orientation = Eigen::Quaterniond(runway_from_enu * it->rotation_enu_flu);
    knots.push_back(knot);
  }
  *trajectory = Trajectory(std::move(knots), touchdown->t - rows.front().t);
  return true;
}

}  // namespace sim
}  // namespace beacon_landing
