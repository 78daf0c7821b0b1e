#include "sim_frames.hpp"

#include <cstdio>
#include <cstdlib>

#include "beacon_landing/params/config_loader.hpp"
#include "beacon_landing/params/yaml_parameter_reader.hpp"
#include "beacon_landing/sim/core_samples.hpp"
#include "beacon_landing/sim/estimator_params.hpp"
#include "beacon_landing/sim/scenario.hpp"
#include "beacon_landing/sim/simulation_run.hpp"

namespace beacon_landing {
namespace bench {
namespace {

[[noreturn]] void die(const std::string& what) {
  std::fprintf(stderr, "beacon_landing_benchmarks: %s\n", what.c_str());
  std::exit(2);
}

/*! Records the simulator's frames and its readings as the core's samples (sim/core_samples.hpp:
 *  the conversions of message_adapters.cpp, without ROS messages in between). */
class RecordingSink : public sim::SimulationSink {
 public:
  explicit RecordingSink(Recording* out) : out_(out) {}

  void onStaticTransforms(double, const std::vector<sim::StaticTransform>& transforms) override {
    for (const sim::StaticTransform& t : transforms) {
      if (t.child_frame == sim::FrameNames::kCamera) out_->base_to_camera = t.base_from_child;
      if (t.child_frame == sim::FrameNames::kImu) base_from_imu_ = Eigen::Quaterniond(t.base_from_child.linear());
      if (t.child_frame == sim::FrameNames::kAltimeter) base_from_altimeter_ = t.base_from_child;
      if (t.child_frame == sim::FrameNames::kMagnetometer)
        base_from_magnetometer_ = Eigen::Quaterniond(t.base_from_child.linear());
    }
  }
  void onImage(double stamp, const cv::Mat& image, const CameraModel& camera) override {
    if (image.type() != CV_8UC1) die("the benchmark needs mono8 frames (scenario camera/bits: 8)");
    out_->camera = camera;
    Event e;
    e.kind = Event::kImage;
    e.frame = static_cast<int>(out_->frames.size());
    out_->events.push_back(e);
    out_->frames.push_back(image.clone());
    out_->frame_stamps.push_back(stamp);
    out_->truth_position.push_back(truth_.position);
    out_->truth_orientation.push_back(truth_.orientation);
  }
  void onImu(double stamp, const sim::ImuReading& r) override {
    Event e;
    e.kind = Event::kImu;
    e.imu = sim::toImuSample(stamp, r, base_from_imu_);
    out_->events.push_back(e);
  }
  void onRange(double stamp, const sim::RangeReading& r) override {
    Event e;
    e.kind = Event::kRange;
    if (sim::toRangeSample(stamp, r, base_from_altimeter_, &e.range)) out_->events.push_back(e);
  }
  void onMagneticField(double stamp, const sim::MagneticReading& r) override {
    Event e;
    e.kind = Event::kMagnetic;
    e.magnetic = sim::toMagneticSample(stamp, r, base_from_magnetometer_);
    out_->events.push_back(e);
  }
  void onGroundTruth(double, const sim::TrajectoryState& truth) override { truth_ = truth; }

 private:
  Recording* out_;
  Eigen::Quaterniond base_from_imu_ = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond base_from_magnetometer_ = Eigen::Quaterniond::Identity();
  Eigen::Isometry3d base_from_altimeter_ = Eigen::Isometry3d::Identity();
  sim::TrajectoryState truth_;
};

}  // namespace

std::string sourcePath(const std::string& relative) {
  return std::string(BEACON_LANDING_SOURCE_DIR) + "/" + relative;
}

GreyImageView Recording::view(int frame) const {
  const cv::Mat& m = frames[static_cast<size_t>(frame)];
  GreyImageView v;
  v.data = m.data;
  v.width = m.cols;
  v.height = m.rows;
  v.step = m.step[0];
  v.bits_per_pixel = 8;
  v.stamp = frame_stamps[static_cast<size_t>(frame)];
  return v;
}

std::shared_ptr<const Recording> record(const std::string& scenario_file, int width, int height,
                                        double duration_s, std::uint64_t seed) {
  sim::Scenario scenario;
  std::string error;
  if (!sim::loadScenario(sourcePath(scenario_file), &scenario, &error)) die(scenario_file + ": " + error);
  const double scale = static_cast<double>(width) / scenario.camera.width;
  scenario.camera.fx *= scale;
  scenario.camera.fy *= scale;
  scenario.camera.cx = (scenario.camera.cx + 0.5) * scale - 0.5;
  scenario.camera.cy = (scenario.camera.cy + 0.5) * static_cast<double>(height) / scenario.camera.height - 0.5;
  scenario.camera.width = width;
  scenario.camera.height = height;
  scenario.camera.bits = 8;
  std::unique_ptr<sim::SimulationRun> run = sim::SimulationRun::create(scenario, seed, &error);
  if (!run) die(scenario_file + ": " + error);

  auto recording = std::make_shared<Recording>();
  recording->scenario_name = scenario.name;
  const std::string yaml = sim::estimatorParametersYaml(scenario, run->trajectory(), seed);
  YamlParameterReader reader;
  if (!YamlParameterReader::fromString(yaml, "simulator parameters", &reader, &error) ||
      !loadEstimatorConfig(reader, &recording->config, &error))
    die("estimator parameters of " + scenario_file + ": " + error);
  RecordingSink sink(recording.get());
  run->run(&sink, duration_s);
  if (recording->frames.empty()) die(scenario_file + ": no frames");
  return recording;
}

Replay::Replay(std::shared_ptr<const Recording> recording, int particle_count)
    : recording_(std::move(recording)), config_(recording_->config) {
  config_.filter.particle_count = particle_count;
  std::string error;
  if (!config_.validate(&error)) die("config: " + error);
  restart();
}

void Replay::restart() {
  estimator_ = std::make_unique<LandingEstimator>(config_);
  std::string error;
  if (!estimator_->setCamera(recording_->camera, recording_->base_to_camera, &error)) die("setCamera: " + error);
  next_event_ = 0;
  frames_processed_ = 0;
}

int Replay::advanceToNextFrame() {
  const std::vector<Event>& events = recording_->events;
  while (next_event_ < events.size()) {
    const Event& e = events[next_event_++];
    switch (e.kind) {
      case Event::kImu: estimator_->addImu(e.imu); break;
      case Event::kRange: estimator_->addRange(e.range); break;
      case Event::kMagnetic: estimator_->addMagneticField(e.magnetic); break;
      case Event::kImage: return e.frame;
    }
  }
  return -1;
}

InputVerdict Replay::process(int frame, FrameResult* result) {
  ++frames_processed_;
  return estimator_->processImage(recording_->view(frame), result);
}

void Replay::warmUp(int frames) {
  FrameResult result;
  for (int i = 0; i < frames; ++i) {
    const int frame = advanceToNextFrame();
    if (frame < 0) die("recording shorter than the warm-up");
    process(frame, &result);
  }
}

}  // namespace bench
}  // namespace beacon_landing
