#pragma once
/*! \file sim_frames.hpp
 *  Benchmark input: one simulated approach recorded into memory (frames and sensor readings in
 *  time order, already converted to the core's samples, as the ROS adapters would), and a
 *  LandingEstimator driven through it. ROS-free: simulator library + core + parameter loader.
 */

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "beacon_landing/core/camera_model.hpp"
#include "beacon_landing/core/estimator_config.hpp"
#include "beacon_landing/core/landing_estimator.hpp"
#include "beacon_landing/core/sensor_samples.hpp"

namespace beacon_landing {
namespace bench {

struct Event {
  enum Kind { kImu, kRange, kMagnetic, kImage } kind = kImu;
  ImuSample imu;
  RangeSample range;
  MagneticSample magnetic;
  int frame = -1;  // index into Recording::frames for kImage
};

struct Recording {
  std::string scenario_name;
  CameraModel camera;
  Eigen::Isometry3d base_to_camera = Eigen::Isometry3d::Identity();
  EstimatorConfig config;  // as the simulator's estimator parameter file gives it
  std::vector<Event> events;
  std::vector<cv::Mat> frames;          // mono8
  std::vector<double> frame_stamps;
  std::vector<Eigen::Vector3d> truth_position;  // per frame, base in runway
  std::vector<Eigen::Quaterniond> truth_orientation;

  GreyImageView view(int frame) const;
};

/*! Simulates \p scenario_file (relative to the package source) with \p width x \p height pixels
 *  (focal length scaled from the scenario's 640 px) for \p duration_s seconds. Exits with a
 *  message on failure: a benchmark without input is no benchmark. */
std::shared_ptr<const Recording> record(const std::string& scenario_file, int width, int height,
                                        double duration_s, std::uint64_t seed = 1);

/*! A LandingEstimator fed from a recording: sensor events are passed through, frames are
 *  processed on request. */
class Replay {
 public:
  Replay(std::shared_ptr<const Recording> recording, int particle_count);

  /*! Feeds every event up to and including the next frame's sensor readings; returns the
   *  frame's index, or -1 at the end of the recording. processImage is NOT called. */
  int advanceToNextFrame();
  /*! processImage on frame \p frame. */
  InputVerdict process(int frame, FrameResult* result);
  /*! Runs whole frames (sensors + processImage) until \p frames frames were processed. */
  void warmUp(int frames);
  /*! Recreates the estimator and starts the recording again. */
  void restart();

  LandingEstimator& estimator() { return *estimator_; }
  const Recording& recording() const { return *recording_; }
  int framesProcessed() const { return frames_processed_; }

 private:
  std::shared_ptr<const Recording> recording_;
  EstimatorConfig config_;
  std::unique_ptr<LandingEstimator> estimator_;
  size_t next_event_ = 0;
  int frames_processed_ = 0;
};

/*! Path of a file in the package source tree. */
std::string sourcePath(const std::string& relative);

}  // namespace bench
}  // namespace beacon_landing
