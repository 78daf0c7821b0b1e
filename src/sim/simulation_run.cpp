#include "beacon_landing/sim/simulation_run.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "beacon_landing/sim/approach_generator.hpp"
#include "beacon_landing/sim/mounts.hpp"
#include "beacon_landing/sim/recorded_approach.hpp"

namespace beacon_landing {
namespace sim {

namespace {

bool inAny(const std::vector<Interval>& intervals, double t) {
  return std::any_of(intervals.begin(), intervals.end(), [t](const Interval& i) { return i.contains(t); });
}

/*! Beacons that light: all but the listed dead ones and a seeded fraction of the rest. */
std::vector<PointSource> litBeaconsOf(const BeaconConfig& config, FastRandom* random) {
  std::vector<bool> dead(config.positions.size(), false);
  for (int index : config.dead_indices) dead[index] = true;
  std::vector<size_t> alive;
  for (size_t i = 0; i < dead.size(); ++i) {
    if (!dead[i]) alive.push_back(i);
  }
  size_t extra = static_cast<size_t>(std::lround(config.dead_fraction * alive.size()));
  while (extra-- > 0 && !alive.empty()) {
    const size_t pick = std::min(alive.size() - 1, static_cast<size_t>(random->uniform() * alive.size()));
    dead[alive[pick]] = true;
    alive.erase(alive.begin() + pick);
  }
  std::vector<PointSource> lit;
  for (size_t i = 0; i < dead.size(); ++i) {
    if (!dead[i]) lit.push_back({Eigen::Vector3d(config.positions[i].x(), config.positions[i].y(), 0.0), config.power_w, config.diameter_m});
  }
  return lit;
}

std::vector<PointSource> hotSpotsOf(const ClutterConfig& clutter, double diameter_m, FastRandom* random) {
  std::vector<PointSource> spots;
  for (int i = 0; i < clutter.hot_spot_count; ++i) {
    const double x = clutter.hot_spot_min_x_m + random->uniform() * (clutter.hot_spot_max_x_m - clutter.hot_spot_min_x_m);
    const double y = (2.0 * random->uniform() - 1.0) * clutter.hot_spot_region_y_m;
    // Hot spots vary in strength around the configured power, like sunlit metal or engines.
    spots.push_back({Eigen::Vector3d(x, y, 0.0), clutter.hot_spot_power_w * (0.3 + 0.9 * random->uniform()), diameter_m});
  }
  return spots;
}

}  // namespace

bool makeCameraModel(const CameraConfig& config, CameraModel* camera, std::string* error) {
  DistortionModel model;
  if (!parseDistortionModel(config.distortion_model, &model)) {
    *error = "camera/distortion_model '" + config.distortion_model + "' is not plumb_bob, rational_polynomial or none";
    return false;
  }
  Eigen::Matrix3d k;
  k << config.fx, 0.0, config.cx, 0.0, config.fy, config.cy, 0.0, 0.0, 1.0;
  if (!CameraModel::create(config.width, config.height, k, model, config.distortion, camera, error)) {
    *error = "camera: " + *error;
    return false;
  }
  return true;
}

bool makeTrajectory(const Scenario& scenario, std::uint64_t seed, Trajectory* trajectory, std::string* error) {
  if (scenario.approach.mode == TrajectoryMode::kRecorded) return loadRecordedApproach(scenario, trajectory, error);
  *trajectory = generateApproach(scenario, seed);
  return true;
}

std::unique_ptr<SimulationRun> SimulationRun::create(const Scenario& scenario, std::uint64_t seed, std::string* error) {
  CameraModel camera;
  Trajectory trajectory;
  if (!makeCameraModel(scenario.camera, &camera, error) || !makeTrajectory(scenario, seed, &trajectory, error)) {
    return nullptr;
  }
  return std::unique_ptr<SimulationRun>(new SimulationRun(scenario, seed, std::move(trajectory), camera));
}

SimulationRun::SimulationRun(const Scenario& scenario, std::uint64_t seed, Trajectory trajectory,
                             const CameraModel& camera)
    : scenario_(scenario),
      trajectory_(std::move(trajectory)),
      camera_(camera),
      base_from_camera_(baseFromCameraOptical(scenario.camera.mount)),
      renderer_(camera, scenario.camera, scenario.scene, scenario.site, seed),
      imu_(scenario.imu, scenario.site, seed),
      altimeter_(scenario.altimeter, seed),
      magnetometer_(scenario.magnetometer, scenario.site, seed),
      fault_random_(seed * 0x94D049BB133111EBull + 29),
      exposure_command_(scenario.camera.exposure) {
  lit_beacons_ = litBeaconsOf(scenario.beacons, &fault_random_);
  world_sources_ = lit_beacons_;
  const std::vector<PointSource> hot_spots = hotSpotsOf(scenario.clutter, scenario.beacons.diameter_m, &fault_random_);
  world_sources_.insert(world_sources_.end(), hot_spots.begin(), hot_spots.end());
  next_glint_time_ = scenario.clutter.glint_rate_hz > 0.0
                         ? -std::log(1.0 - fault_random_.uniform()) / scenario.clutter.glint_rate_hz
                         : std::numeric_limits<double>::infinity();
}

std::vector<StaticTransform> SimulationRun::staticTransforms() const {
  return {{FrameNames::kCamera, base_from_camera_},
          {FrameNames::kImu, baseFromMount(scenario_.imu.mount)},
          {FrameNames::kAltimeter, baseFromMount(scenario_.altimeter.mount)},
          {FrameNames::kMagnetometer, baseFromMount(scenario_.magnetometer.mount)}};
}

void SimulationRun::updateGlints(double t) {
  for (Glint& glint : glints_) --glint.frames_left;
  glints_.erase(std::remove_if(glints_.begin(), glints_.end(), [](const Glint& g) { return g.frames_left <= 0; }),
                glints_.end());
  const ClutterConfig& clutter = scenario_.clutter;
  while (next_glint_time_ <= t) {
    Glint glint;
    glint.spot.pixel = Eigen::Vector2d(fault_random_.uniform() * camera_.width(), fault_random_.uniform() * camera_.height());
    glint.spot.signal = clutter.glint_level * (0.5 + fault_random_.uniform());
    glint.frames_left = 1 + static_cast<int>(fault_random_.uniform() * clutter.glint_max_frames);
    glints_.push_back(glint);
    next_glint_time_ += -std::log(1.0 - fault_random_.uniform()) / clutter.glint_rate_hz;
  }
  glint_spots_.clear();
  for (const Glint& glint : glints_) glint_spots_.push_back(glint.spot);
}

bool SimulationRun::frameDropped(double t) {
  // Always draw, so that the dropped-frame pattern does not shift other random streams.
  const bool random_drop = fault_random_.uniform() < scenario_.faults.dropped_frame_fraction;
  return random_drop || inAny(scenario_.faults.dropped_intervals, t);
}

void SimulationRun::emitCameraFrame(SimulationSink* sink, double t) {
  const TrajectoryState truth = trajectory_.at(t);
  const double stamp = kEpochS + t;
  sink->onGroundTruth(stamp, truth);
  updateGlints(t);
  if (frameDropped(t)) return;

  Eigen::Isometry3d runway_from_base = Eigen::Isometry3d::Identity();
  runway_from_base.linear() = truth.orientation.toRotationMatrix();
  runway_from_base.translation() = truth.position;
  FrameContent content;
  content.runway_from_camera = runway_from_base * base_from_camera_;
  const bool blackout = inAny(scenario_.faults.blackout_intervals, t);
  content.sources = &world_sources_;
  content.spots = &glint_spots_;
  content.blinding = inAny(scenario_.faults.blinding_intervals, t);
  content.lens_covered = blackout;
  renderer_.setExposure(exposure_command_.load());
  renderer_.render(content, &image_);
  sink->onImage(stamp, image_, camera_);
}

void SimulationRun::run(SimulationSink* sink, double max_duration_s, const std::atomic<bool>* keep_going) {
  double end = trajectory_.endTime();
  if (scenario_.max_duration_s > 0.0) end = std::min(end, scenario_.max_duration_s);
  if (max_duration_s > 0.0) end = std::min(end, max_duration_s);
  sink->onStaticTransforms(kEpochS, staticTransforms());

  // Each stream ticks at k / rate exactly; at equal times the IMU goes first so that an image
  // never arrives before the attitude it was taken with.
  enum Stream { kImu, kMagnetometer, kAltimeter, kCamera, kStreamCount };
  const double rates[kStreamCount] = {scenario_.imu.rate_hz, scenario_.magnetometer.rate_hz,
                                      scenario_.altimeter.rate_hz, scenario_.camera.rate_hz};
  long ticks[kStreamCount] = {0, 0, 0, 0};
  while (!keep_going || keep_going->load()) {
    int next = 0;
    for (int s = 1; s < kStreamCount; ++s) {
      if (ticks[s] / rates[s] < ticks[next] / rates[next]) next = s;
    }
    const double t = ticks[next] / rates[next];
    if (t > end) break;
    ++ticks[next];
    const double stamp = kEpochS + t;
    switch (next) {
      case kImu:
        sink->onImu(stamp, imu_.read(trajectory_.at(t)));
        break;
      case kMagnetometer:
        sink->onMagneticField(stamp, magnetometer_.read(trajectory_.at(t)));
        break;
      case kAltimeter:
        sink->onRange(stamp, altimeter_.read(trajectory_.at(t)));
        break;
      default:
        emitCameraFrame(sink, t);
        break;
    }
  }
}

}  // namespace sim
}  // namespace beacon_landing
