#include "beacon_landing/sim/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

namespace beacon_landing {
namespace sim {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct ScenarioError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string formatNumber(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%g", v);
  return buffer;
}

/*! An admissible interval for a number, open or closed at each end. */
struct Range {
  double low = -kInf;
  double high = kInf;
  bool low_open = false;
  bool high_open = false;

  bool contains(double v) const {
    return std::isfinite(v) && (low_open ? v > low : v >= low) && (high_open ? v < high : v <= high);
  }
  std::string describe() const {
    if (high == kInf) return std::string("must be ") + (low_open ? "> " : ">= ") + formatNumber(low);
    return std::string("must be in ") + (low_open ? "(" : "[") + formatNumber(low) + ", " +
           formatNumber(high) + (high_open ? ")" : "]");
  }
};

Range positive() { return {0.0, kInf, true, false}; }
Range nonNegative() { return {0.0, kInf, false, false}; }
Range closed(double low, double high) { return {low, high, false, false}; }
Range openClosed(double low, double high) { return {low, high, true, false}; }
Range anyFinite() { return {-kInf, kInf, true, true}; }

/*! One YAML map being read: remembers the keys taken so that leftovers (typos) are reported. */
class Section {
 public:
  /*! \p node may be undefined (the section is absent: every key keeps its default). */
  Section(YAML::Node node, std::string path) : node_(std::move(node)), path_(std::move(path)) {
    if (node_.IsDefined() && !node_.IsMap()) throw ScenarioError(where("") + " must be a map");
  }

  void number(const char* key, double* out, const Range& range) {
    const YAML::Node v = take(key);
    if (!v.IsDefined()) return;
    const double value = scalar<double>(v, key, "a number");
    if (!range.contains(value)) throw ScenarioError(where(key) + " " + range.describe());
    *out = value;
  }

  void integer(const char* key, int* out, int low, int high) {
    const YAML::Node v = take(key);
    if (!v.IsDefined()) return;
    const int value = scalar<int>(v, key, "an integer");
    if (value < low || value > high) {
      throw ScenarioError(where(key) + " must be in [" + std::to_string(low) + ", " +
                          std::to_string(high) + "]");
    }
    *out = value;
  }

  void flag(const char* key, bool* out) {
    const YAML::Node v = take(key);
    if (v.IsDefined()) *out = scalar<bool>(v, key, "true or false");
  }

  void text(const char* key, std::string* out) {
    const YAML::Node v = take(key);
    if (v.IsDefined()) *out = scalar<std::string>(v, key, "a string");
  }

  /*! A list of numbers; \p size 0 accepts any length. */
  void numbers(const char* key, std::vector<double>* out, size_t size, const Range& range) {
    const YAML::Node v = take(key);
    if (!v.IsDefined()) return;
    if (!v.IsSequence() || (size != 0 && v.size() != size)) {
      throw ScenarioError(where(key) + " must be a list of " +
                          (size ? std::to_string(size) + " " : std::string()) + "numbers");
    }
    std::vector<double> values;
    for (const auto& item : v) {
      values.push_back(scalar<double>(item, key, "a list of numbers"));
      if (!range.contains(values.back())) throw ScenarioError(where(key) + " entries " + range.describe());
    }
    *out = values;
  }

  void vector3(const char* key, Eigen::Vector3d* out) {
    std::vector<double> values;
    numbers(key, &values, 3, anyFinite());
    if (!values.empty()) *out = Eigen::Vector3d(values[0], values[1], values[2]);
  }

  void points(const char* key, std::vector<Eigen::Vector2d>* out) {
    const YAML::Node v = take(key);
    if (!v.IsDefined()) return;
    if (!v.IsSequence()) throw ScenarioError(where(key) + " must be a list of [x, y]");
    out->clear();
    for (const auto& item : v) {
      if (!item.IsSequence() || item.size() != 2) throw ScenarioError(where(key) + " must be a list of [x, y]");
      out->emplace_back(scalar<double>(item[0], key, "a list of [x, y]"),
                        scalar<double>(item[1], key, "a list of [x, y]"));
    }
  }

  void intervals(const char* key, std::vector<Interval>* out) {
    const YAML::Node v = take(key);
    if (!v.IsDefined()) return;
    if (!v.IsSequence()) throw ScenarioError(where(key) + " must be a list of [start_s, end_s]");
    out->clear();
    for (const auto& item : v) {
      if (!item.IsSequence() || item.size() != 2) {
        throw ScenarioError(where(key) + " must be a list of [start_s, end_s]");
      }
      Interval interval{scalar<double>(item[0], key, "a list of [start_s, end_s]"),
                        scalar<double>(item[1], key, "a list of [start_s, end_s]")};
      if (!(interval.end_s >= interval.start_s)) throw ScenarioError(where(key) + " has an interval ending before it starts");
      out->push_back(interval);
    }
  }

  void mount(const char* key, Mount* out) {
    Section s = child(key);
    s.vector3("xyz_m", &out->xyz_m);
    s.vector3("rpy_deg", &out->rpy_deg);
    s.finish();
  }

  Section child(const char* key) { return Section(take(key), where(key)); }

  /*! Throws for the first key that nobody asked for. */
  void finish() const {
    if (!node_.IsDefined()) return;
    for (const auto& entry : node_) {
      const std::string key = entry.first.as<std::string>();
      if (!taken_.count(key)) throw ScenarioError("unknown key '" + where(key) + "'");
    }
  }

  std::string where(const std::string& key) const {
    if (path_.empty()) return key;
    return key.empty() ? path_ : path_ + "/" + key;
  }

 private:
  YAML::Node take(const char* key) {
    taken_.insert(key);
    if (!node_.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
    // Read through a const node: the non-const operator[] would insert the key.
    const YAML::Node& map = node_;
    return map[key];
  }

  template <typename T>
  T scalar(const YAML::Node& v, const char* key, const char* expected) const {
    if (!v.IsScalar()) throw ScenarioError(where(key) + " must be " + expected);
    try {
      return v.as<T>();
    } catch (const YAML::Exception&) {
      throw ScenarioError(where(key) + " must be " + expected);
    }
  }

  YAML::Node node_;
  std::string path_;
  std::set<std::string> taken_;
};

std::string resolvePath(const std::string& path, const std::string& base_dir) {
  if (path.empty() || path[0] == '/' || base_dir.empty()) return path;
  return base_dir + "/" + path;
}

void readSite(Section s, SiteConfig* c) {
  s.number("runway_azimuth_deg", &c->runway_azimuth_deg, closed(0.0, 360.0));
  s.number("runway_width_m", &c->runway_width_m, positive());
  s.number("runway_start_x_m", &c->runway_start_x_m, anyFinite());
  s.number("runway_end_x_m", &c->runway_end_x_m, anyFinite());
  s.number("magnetic_inclination_deg", &c->magnetic_inclination_deg, closed(-90.0, 90.0));
  s.number("magnetic_declination_deg", &c->magnetic_declination_deg, closed(-180.0, 180.0));
  s.number("magnetic_field_t", &c->magnetic_field_t, openClosed(0.0, 1e-3));
  s.finish();
  if (c->runway_end_x_m <= c->runway_start_x_m) {
    throw ScenarioError(s.where("runway_end_x_m") + " must be greater than runway_start_x_m");
  }
}

void readBeacons(Section s, BeaconConfig* c) {
  s.points("positions", &c->positions);
  s.number("power_w", &c->power_w, positive());
  s.number("diameter_m", &c->diameter_m, positive());
  std::vector<double> dead;
  s.numbers("dead_indices", &dead, 0, nonNegative());
  for (double index : dead) {
    if (index != std::floor(index) || index >= static_cast<double>(c->positions.size())) {
      throw ScenarioError(s.where("dead_indices") + " must hold indices into beacons/positions");
    }
    c->dead_indices.push_back(static_cast<int>(index));
  }
  s.number("dead_fraction", &c->dead_fraction, closed(0.0, 1.0));
  s.finish();
  if (c->positions.empty()) throw ScenarioError(s.where("positions") + " must not be empty");
}

void readApproach(Section s, ApproachConfig* c, const std::string& base_dir) {
  std::string mode = "synthetic";
  s.text("mode", &mode);
  if (mode == "synthetic") {
    c->mode = TrajectoryMode::kSynthetic;
  } else if (mode == "recorded") {
    c->mode = TrajectoryMode::kRecorded;
  } else {
    throw ScenarioError(s.where("mode") + " must be 'synthetic' or 'recorded'");
  }
  s.text("recorded_csv", &c->recorded_csv);
  c->recorded_csv = resolvePath(c->recorded_csv, base_dir);
  s.number("recorded_start_s", &c->recorded_start_s, nonNegative());
  s.number("start_distance_m", &c->start_distance_m, closed(50.0, 20000.0));
  s.number("glide_slope_deg", &c->glide_slope_deg, openClosed(0.0, 15.0));
  s.number("airspeed_mps", &c->airspeed_mps, closed(5.0, 100.0));
  s.number("lateral_offset_m", &c->lateral_offset_m, anyFinite());
  s.number("vertical_offset_m", &c->vertical_offset_m, anyFinite());
  s.number("angle_of_attack_deg", &c->angle_of_attack_deg, closed(-5.0, 15.0));
  s.number("max_bank_deg", &c->max_bank_deg, openClosed(0.0, 45.0));
  s.number("flare_time_constant_s", &c->flare_time_constant_s, openClosed(0.0, 10.0));
  s.number("touchdown_sink_mps", &c->touchdown_sink_mps, openClosed(0.0, 3.0));
  s.number("rollout_deceleration_mps2", &c->rollout_deceleration_mps2, openClosed(0.0, 10.0));
  s.number("stop_hold_s", &c->stop_hold_s, nonNegative());
  s.number("ground_height_m", &c->ground_height_m, positive());
  s.finish();
  if (c->mode == TrajectoryMode::kRecorded && c->recorded_csv.empty()) {
    throw ScenarioError(s.where("recorded_csv") + " is required in recorded mode");
  }
}

void readWind(Section s, WindConfig* c, double airspeed) {
  s.number("crosswind_mps", &c->crosswind_mps, anyFinite());
  s.number("headwind_mps", &c->headwind_mps, anyFinite());
  s.flag("decrab", &c->decrab);
  s.number("decrab_height_m", &c->decrab_height_m, positive());
  s.finish();
  if (std::hypot(c->crosswind_mps, c->headwind_mps) > 0.6 * airspeed) {
    throw ScenarioError(s.where("crosswind_mps") + " and headwind_mps must stay below 0.6 * airspeed");
  }
}

void readTurbulence(Section s, TurbulenceConfig* c) {
  s.number("attitude_sigma_deg", &c->attitude_sigma_deg, closed(0.0, 10.0));
  s.number("gust_sigma_mps", &c->gust_sigma_mps, closed(0.0, 10.0));
  s.number("time_constant_s", &c->time_constant_s, openClosed(0.0, 60.0));
  s.finish();
}

void readCamera(Section s, CameraConfig* c) {
  s.integer("width", &c->width, 16, 8192);
  s.integer("height", &c->height, 16, 8192);
  s.number("fx", &c->fx, positive());
  s.number("fy", &c->fy, positive());
  s.number("cx", &c->cx, anyFinite());
  s.number("cy", &c->cy, anyFinite());
  s.text("distortion_model", &c->distortion_model);
  s.numbers("distortion", &c->distortion, 0, anyFinite());
  s.number("rate_hz", &c->rate_hz, closed(1.0, 200.0));
  s.integer("bits", &c->bits, 8, 16);
  if (c->bits != 8 && c->bits != 16) throw ScenarioError(s.where("bits") + " must be 8 or 16");
  s.mount("mount", &c->mount);
  s.number("exposure", &c->exposure, positive());
  s.number("psf_sigma_px", &c->psf_sigma_px, closed(0.3, 10.0));
  s.number("responsivity", &c->responsivity, positive());
  s.number("full_well_electrons", &c->full_well_electrons, positive());
  s.number("read_noise", &c->read_noise, closed(0.0, 0.5));
  s.number("fixed_pattern_gain_sigma", &c->fixed_pattern_gain_sigma, closed(0.0, 0.5));
  s.number("fixed_pattern_offset_sigma", &c->fixed_pattern_offset_sigma, closed(0.0, 0.5));
  s.number("blooming_fraction", &c->blooming_fraction, closed(0.0, 1.0));
  s.finish();
}

void readScene(Section s, SceneConfig* c) {
  s.number("sky_horizon_level", &c->sky_horizon_level, closed(0.0, 1.0));
  s.number("sky_zenith_level", &c->sky_zenith_level, closed(0.0, 1.0));
  s.number("ground_level", &c->ground_level, closed(0.0, 1.0));
  s.number("ground_texture_contrast", &c->ground_texture_contrast, closed(0.0, 1.0));
  s.number("runway_level", &c->runway_level, closed(0.0, 1.0));
  s.number("visibility_m", &c->visibility_m, positive());
  s.integer("seed_offset", &c->seed_offset, 0, 1 << 30);
  s.finish();
}

void readClutter(Section s, ClutterConfig* c) {
  s.integer("hot_spot_count", &c->hot_spot_count, 0, 10000);
  s.number("hot_spot_power_w", &c->hot_spot_power_w, nonNegative());
  s.number("hot_spot_min_x_m", &c->hot_spot_min_x_m, anyFinite());
  s.number("hot_spot_max_x_m", &c->hot_spot_max_x_m, anyFinite());
  s.number("hot_spot_region_y_m", &c->hot_spot_region_y_m, positive());
  s.number("glint_rate_hz", &c->glint_rate_hz, closed(0.0, 1000.0));
  s.integer("glint_max_frames", &c->glint_max_frames, 1, 100);
  s.number("glint_level", &c->glint_level, nonNegative());
  s.finish();
  if (c->hot_spot_max_x_m <= c->hot_spot_min_x_m) {
    throw ScenarioError(s.where("hot_spot_max_x_m") + " must be greater than hot_spot_min_x_m");
  }
}

void readFaults(Section s, FaultConfig* c) {
  s.number("dropped_frame_fraction", &c->dropped_frame_fraction, closed(0.0, 1.0));
  s.intervals("dropped_intervals", &c->dropped_intervals);
  s.intervals("blinding_intervals", &c->blinding_intervals);
  s.intervals("blackout_intervals", &c->blackout_intervals);
  s.finish();
}

void readImu(Section s, ImuConfig* c) {
  s.number("rate_hz", &c->rate_hz, closed(1.0, 1000.0));
  s.mount("mount", &c->mount);
  s.number("yaw_bias_deg", &c->yaw_bias_deg, closed(-180.0, 180.0));
  s.number("yaw_drift_deg_per_min", &c->yaw_drift_deg_per_min, anyFinite());
  s.number("roll_pitch_error_deg", &c->roll_pitch_error_deg, closed(0.0, 10.0));
  s.number("orientation_noise_deg", &c->orientation_noise_deg, closed(0.0, 10.0));
  s.number("gyro_noise_radps", &c->gyro_noise_radps, nonNegative());
  s.number("gyro_bias_radps", &c->gyro_bias_radps, nonNegative());
  s.number("accel_noise_mps2", &c->accel_noise_mps2, nonNegative());
  s.number("accel_bias_mps2", &c->accel_bias_mps2, nonNegative());
  s.finish();
}

void readAltimeter(Section s, AltimeterConfig* c) {
  s.number("rate_hz", &c->rate_hz, closed(0.1, 1000.0));
  s.mount("mount", &c->mount);
  s.number("noise_m", &c->noise_m, nonNegative());
  s.number("outlier_fraction", &c->outlier_fraction, closed(0.0, 1.0));
  s.number("min_range_m", &c->min_range_m, nonNegative());
  s.number("max_range_m", &c->max_range_m, positive());
  s.number("field_of_view_deg", &c->field_of_view_deg, openClosed(0.0, 180.0));
  s.finish();
  if (c->max_range_m <= c->min_range_m) throw ScenarioError(s.where("max_range_m") + " must exceed min_range_m");
}

void readMagnetometer(Section s, MagnetometerConfig* c) {
  s.number("rate_hz", &c->rate_hz, closed(0.1, 1000.0));
  s.mount("mount", &c->mount);
  s.number("noise_t", &c->noise_t, nonNegative());
  s.vector3("hard_iron_t", &c->hard_iron_t);
  s.finish();
}

void readPrior(Section s, PriorConfig* c) {
  s.number("sigma_xy_m", &c->sigma_xy_m, nonNegative());
  s.number("sigma_z_m", &c->sigma_z_m, nonNegative());
  s.number("sigma_yaw_deg", &c->sigma_yaw_deg, closed(0.0, 180.0));
  s.number("yaw_bias_deg", &c->yaw_bias_deg, closed(-180.0, 180.0));
  s.finish();
}

void readScenario(const YAML::Node& root, const std::string& base_dir, Scenario* out) {
  Scenario s;
  Section top(root, "");
  top.text("name", &s.name);
  top.number("max_duration_s", &s.max_duration_s, nonNegative());
  readSite(top.child("site"), &s.site);
  readBeacons(top.child("beacons"), &s.beacons);
  readApproach(top.child("approach"), &s.approach, base_dir);
  readWind(top.child("wind"), &s.wind, s.approach.airspeed_mps);
  readTurbulence(top.child("turbulence"), &s.turbulence);
  readCamera(top.child("camera"), &s.camera);
  readScene(top.child("scene"), &s.scene);
  readClutter(top.child("clutter"), &s.clutter);
  readFaults(top.child("faults"), &s.faults);
  readImu(top.child("imu"), &s.imu);
  readAltimeter(top.child("altimeter"), &s.altimeter);
  readMagnetometer(top.child("magnetometer"), &s.magnetometer);
  readPrior(top.child("prior"), &s.prior);
  top.finish();
  *out = s;
}

}  // namespace

std::vector<Eigen::Vector2d> defaultBeaconLayout() {
  std::vector<Eigen::Vector2d> layout;
  for (double y : {12.0, -12.0}) {
    for (int i = 0; i < 8; ++i) layout.emplace_back(-100.0 + 100.0 * i, y);
  }
  return layout;
}

bool loadScenarioFromString(const std::string& yaml, const std::string& base_dir,
                            Scenario* scenario, std::string* error) {
  try {
    const YAML::Node root = YAML::Load(yaml);
    if (!root.IsMap()) {
      *error = "a scenario must be a YAML map";
      return false;
    }
    readScenario(root, base_dir, scenario);
    return true;
  } catch (const ScenarioError& e) {
    *error = e.what();
  } catch (const YAML::Exception& e) {
    *error = std::string("YAML error: ") + e.what();
  }
  return false;
}

bool loadScenario(const std::string& path, Scenario* scenario, std::string* error) {
  std::ifstream file(path);
  if (!file) {
    *error = path + ": cannot be read";
    return false;
  }
  std::stringstream text;
  text << file.rdbuf();
  const size_t slash = path.find_last_of('/');
  const std::string base_dir = slash == std::string::npos ? "." : path.substr(0, slash);
  if (!loadScenarioFromString(text.str(), base_dir, scenario, error)) {
    *error = path + ": " + *error;
    return false;
  }
  return true;
}

}  // namespace sim
}  // namespace beacon_landing
