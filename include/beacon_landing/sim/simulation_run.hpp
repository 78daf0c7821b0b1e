#pragma once
/*! \file simulation_run.hpp
 *  One simulated landing as a time-ordered stream of events. The bag writer and the live node
 *  share all of the generation and differ only in the sink they hand to run().
 */

#include <Eigen/Geometry>
#include <atomic>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "beacon_landing/core/camera_model.hpp"
#include "beacon_landing/sim/ir_renderer.hpp"
#include "beacon_landing/sim/scenario.hpp"
#include "beacon_landing/sim/sensors.hpp"
#include "beacon_landing/sim/trajectory.hpp"

namespace beacon_landing {
namespace sim {

/*! Frame names of the stream (tf and message headers). */
struct FrameNames {
  static constexpr const char* kRunway = "runway";
  static constexpr const char* kBase = "base_link";
  static constexpr const char* kCamera = "camera_optical";
  static constexpr const char* kImu = "imu_link";
  static constexpr const char* kAltimeter = "altimeter_link";
  static constexpr const char* kMagnetometer = "mag_link";
};

/*! A fixed transform base_link -> child. */
struct StaticTransform {
  std::string child_frame;
  Eigen::Isometry3d base_from_child = Eigen::Isometry3d::Identity();
};

/*! Receives the events of a run in time order; stamps are seconds on the simulation clock. */
class SimulationSink {
 public:
  virtual ~SimulationSink() = default;
  /*! Called once, before any other event, stamped at the start. */
  virtual void onStaticTransforms(double stamp, const std::vector<StaticTransform>& transforms) = 0;
  /*! A raw camera frame; \p camera describes it (CameraInfo). */
  virtual void onImage(double stamp, const cv::Mat& image, const CameraModel& camera) = 0;
  virtual void onImu(double stamp, const ImuReading& reading) = 0;
  virtual void onRange(double stamp, const RangeReading& reading) = 0;
  virtual void onMagneticField(double stamp, const MagneticReading& reading) = 0;
  /*! base_link in the runway frame, at every camera stamp (dropped frames included). */
  virtual void onGroundTruth(double stamp, const TrajectoryState& truth) = 0;
};

class SimulationRun {
 public:
  /*! Stamp of trajectory time 0: fixed so that runs are reproducible bit for bit. */
  static constexpr double kEpochS = 1000.0;

  /*! Builds the trajectory, the camera and the sensors. Returns null and sets \p error when the
   *  scenario cannot be simulated (bad intrinsics, unreadable recording). */
  static std::unique_ptr<SimulationRun> create(const Scenario& scenario, std::uint64_t seed, std::string* error);

  /*! Streams every event up to the end of the trajectory, or \p max_duration_s of it (0: no
   *  limit besides the scenario's own max_duration_s). Stops early when \p keep_going turns
   *  false (the live node shutting down). */
  void run(SimulationSink* sink, double max_duration_s = 0.0, const std::atomic<bool>* keep_going = nullptr);

  /*! Relative exposure for the frames to come; safe to call from another thread. */
  void setExposure(double exposure) { exposure_command_.store(exposure); }

  const Scenario& scenario() const { return scenario_; }
  const Trajectory& trajectory() const { return trajectory_; }
  const CameraModel& camera() const { return camera_; }
  std::vector<StaticTransform> staticTransforms() const;
  /*! Beacons that light (dead ones removed), runway frame. */
  const std::vector<PointSource>& litBeacons() const { return lit_beacons_; }

 private:
  SimulationRun(const Scenario& scenario, std::uint64_t seed, Trajectory trajectory, const CameraModel& camera);
  void emitCameraFrame(SimulationSink* sink, double t);
  void updateGlints(double t);
  bool frameDropped(double t);

  Scenario scenario_;
  Trajectory trajectory_;
  CameraModel camera_;
  Eigen::Isometry3d base_from_camera_;
  IrRenderer renderer_;
  ImuSimulator imu_;
  AltimeterSimulator altimeter_;
  MagnetometerSimulator magnetometer_;
  FastRandom fault_random_;
  std::atomic<double> exposure_command_;

  std::vector<PointSource> lit_beacons_;
  std::vector<PointSource> world_sources_;  // lit beacons and hot spots
  struct Glint {
    ImageSpot spot;
    int frames_left = 0;
  };
  std::vector<Glint> glints_;
  std::vector<ImageSpot> glint_spots_;
  double next_glint_time_ = 0.0;
  cv::Mat image_;
};

/*! The camera of a scenario; false with the reason when its intrinsics are invalid. */
bool makeCameraModel(const CameraConfig& config, CameraModel* camera, std::string* error);

/*! The trajectory of a scenario (synthetic or recorded). */
bool makeTrajectory(const Scenario& scenario, std::uint64_t seed, Trajectory* trajectory, std::string* error);

}  // namespace sim
}  // namespace beacon_landing
