#pragma once
/*! \file scenario.hpp
 *  Everything a simulated landing is made of, as read from a YAML file in config/scenarios. The member
 *  defaults are the values of default.yaml; a scenario file may give any subset of the keys.
 *  Angles are stored in the units of their YAML key (the key names carry the unit).
 */

#include <Eigen/Core>
#include <string>
#include <vector>

namespace beacon_landing {
namespace sim {

/*! A rigid mount on the airframe: translation in base_link and Z-Y-X Euler angles (FLU). */
struct Mount {
  Eigen::Vector3d xyz_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy_deg = Eigen::Vector3d::Zero();  // roll, pitch, yaw
};

/*! A closed time interval [start, end] in seconds after the start of the approach. */
struct Interval {
  double start_s = 0.0;
  double end_s = 0.0;
  bool contains(double t) const { return t >= start_s && t <= end_s; }
};

/*! The paper's layout: two lines of eight beacons at y = +-12 m from x = -100 m to 600 m. */
std::vector<Eigen::Vector2d> defaultBeaconLayout();

struct SiteConfig {
  double runway_azimuth_deg = 107.0;         // true bearing of the landing direction
  double runway_width_m = 30.0;              // paved surface, centred on the centreline
  double runway_start_x_m = -150.0;          // paved surface from this x ...
  double runway_end_x_m = 900.0;             // ... to this x
  double magnetic_inclination_deg = 67.0;    // dip of the field below the horizon
  double magnetic_declination_deg = 8.0;     // magnetic north east of true north
  double magnetic_field_t = 5.2e-5;          // total intensity
};

struct BeaconConfig {
  std::vector<Eigen::Vector2d> positions = defaultBeaconLayout();  // runway frame, on the ground
  double power_w = 30.0;                     // radiant power of each beacon
  double diameter_m = 0.15;                  // physical size of the emitter
  std::vector<int> dead_indices;             // beacons that never light
  double dead_fraction = 0.0;                // plus this fraction of the rest, drawn per seed
};

enum class TrajectoryMode { kSynthetic, kRecorded };

struct ApproachConfig {
  TrajectoryMode mode = TrajectoryMode::kSynthetic;
  std::string recorded_csv;                  // recorded mode; relative to the scenario file
  double recorded_start_s = 0.0;             // recorded mode: replay from this t_s (0: file start)
  double start_distance_m = 1000.0;          // synthetic: along-track distance to the landing point
  double glide_slope_deg = 3.0;
  double airspeed_mps = 25.0;
  double lateral_offset_m = 15.0;            // initial offset to the left of the centreline
  double vertical_offset_m = 5.0;            // initial offset above the glide slope
  double angle_of_attack_deg = 3.0;          // nose-up attitude above the flight path
  double max_bank_deg = 20.0;
  double flare_time_constant_s = 1.5;        // exponential flare: dh/dt = -(h + h0) / tau
  double touchdown_sink_mps = 0.3;           // sets h0 = sink * tau
  double rollout_deceleration_mps2 = 2.0;
  double stop_hold_s = 2.0;                  // keeps standing still this long at the end
  double ground_height_m = 0.8;              // base_link above the runway with wheels down
};

struct WindConfig {
  double crosswind_mps = 0.0;                // positive: from the right, blowing towards +y
  double headwind_mps = 0.0;
  bool decrab = false;                       // align the nose with the track before touchdown
  double decrab_height_m = 4.0;              // decrab starts at this height above touchdown
};

struct TurbulenceConfig {
  double attitude_sigma_deg = 0.3;           // steady-state RMS on roll, pitch and yaw
  double gust_sigma_mps = 0.4;               // lateral and vertical gust speed RMS
  double time_constant_s = 1.5;              // correlation time of both
};

struct CameraConfig {
  int width = 640;
  int height = 512;
  double fx = 900.0, fy = 900.0, cx = 319.5, cy = 255.5;
  std::string distortion_model = "plumb_bob";
  std::vector<double> distortion = {-0.05, 0.01, 0.0, 0.0, 0.0};
  double rate_hz = 25.0;
  int bits = 8;                              // 8 (mono8) or 16 (mono16, 12 significant bits)
  Mount mount{{1.0, 0.0, 0.1}, {0.0, 5.0, 0.0}};  // x-forward camera body; pitch > 0 looks down
  double exposure = 1.0;                     // relative multiplier, changeable per frame
  double psf_sigma_px = 0.7;
  double responsivity = 7.0e4;               // integrated signal (full scales) per W/m^2
  double full_well_electrons = 20000.0;      // shot noise: full scale holds this many electrons
  double read_noise = 0.003;                 // RMS, fraction of full scale
  double fixed_pattern_gain_sigma = 0.01;    // per-pixel gain spread
  double fixed_pattern_offset_sigma = 0.002; // per-pixel offset spread, fraction of full scale
  double blooming_fraction = 0.05;           // of the saturated excess, spilled along the column
};

struct SceneConfig {
  double sky_horizon_level = 0.16;           // background brightness, fraction of full scale
  double sky_zenith_level = 0.06;
  double ground_level = 0.12;
  double ground_texture_contrast = 0.25;     // relative RMS modulation of the ground level
  double runway_level = 0.07;
  double visibility_m = 5000.0;              // extinction length for beacons and haze
  int seed_offset = 0;                       // varies the ground texture independently
};

struct ClutterConfig {
  int hot_spot_count = 0;                    // static bright points on the ground
  double hot_spot_power_w = 30.0;            // each; as bright as a beacon at the same range
  double hot_spot_min_x_m = -300.0;          // scattered over this stretch along the runway
  double hot_spot_max_x_m = 900.0;
  double hot_spot_region_y_m = 60.0;         // within +-this of the centreline
  double glint_rate_hz = 0.0;                // random bright dots per second
  int glint_max_frames = 3;                  // each lasts 1..this many frames
  double glint_level = 1.5;                  // integrated signal, full scales (a beacon at 1 km: ~1.7)
};

struct FaultConfig {
  double dropped_frame_fraction = 0.0;
  std::vector<Interval> dropped_intervals;
  std::vector<Interval> blinding_intervals;  // sun in the image: most of it saturated
  std::vector<Interval> blackout_intervals;  // lens covered: no light at all
};

struct ImuConfig {
  double rate_hz = 100.0;
  Mount mount{{0.1, 0.0, 0.0}, {0.0, 0.0, 90.0}};
  double yaw_bias_deg = 4.0;                 // constant heading error of the attitude solution
  double yaw_drift_deg_per_min = 0.5;
  double roll_pitch_error_deg = 0.3;         // constant offsets, drawn per seed with this sigma
  double orientation_noise_deg = 0.05;       // white noise on each axis
  double gyro_noise_radps = 0.002;
  double gyro_bias_radps = 0.001;            // drawn per seed with this sigma
  double accel_noise_mps2 = 0.05;
  double accel_bias_mps2 = 0.1;              // drawn per seed with this sigma, each axis
};

struct AltimeterConfig {
  double rate_hz = 20.0;
  Mount mount{{0.2, 0.0, -0.2}, {0.0, 90.0, 0.0}};  // +x points down
  double noise_m = 0.05;
  double outlier_fraction = 0.02;            // uniform in [min, max] range instead of the truth
  double min_range_m = 0.1;
  double max_range_m = 40.0;                 // beyond: +inf (REP 117)
  double field_of_view_deg = 3.0;
};

struct MagnetometerConfig {
  double rate_hz = 50.0;
  Mount mount{{0.3, 0.1, 0.0}, {180.0, 0.0, 45.0}};
  double noise_t = 2.0e-7;
  Eigen::Vector3d hard_iron_t{1.0e-6, -0.5e-6, 0.8e-6};  // in the sensor frame
};

/*! The INS guess at the start handed to the estimator, and its spread. */
struct PriorConfig {
  double sigma_xy_m = 100.0;
  double sigma_z_m = 10.0;
  double sigma_yaw_deg = 5.0;
  double yaw_bias_deg = 0.0;  // constant heading error of the prior, added to the random one
};

struct Scenario {
  std::string name = "default";
  double max_duration_s = 0.0;               // 0: until the aircraft has stopped
  SiteConfig site;
  BeaconConfig beacons;
  ApproachConfig approach;
  WindConfig wind;
  TurbulenceConfig turbulence;
  CameraConfig camera;
  SceneConfig scene;
  ClutterConfig clutter;
  FaultConfig faults;
  ImuConfig imu;
  AltimeterConfig altimeter;
  MagnetometerConfig magnetometer;
  PriorConfig prior;
};

/*! Reads a scenario file; relative paths inside it are resolved against its directory. Returns
 *  false with a message naming the offending key ("approach/glide_slope_deg must be in (0, 15]",
 *  "unknown key 'camera/fxx'") for a bad value, a wrong type or an unknown key. */
bool loadScenario(const std::string& path, Scenario* scenario, std::string* error);

/*! The same from YAML text; \p base_dir resolves relative paths. */
bool loadScenarioFromString(const std::string& yaml, const std::string& base_dir,
                            Scenario* scenario, std::string* error);

}  // namespace sim
}  // namespace beacon_landing
