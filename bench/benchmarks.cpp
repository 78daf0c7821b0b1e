/*! \file benchmarks.cpp
 *  beacon_landing_benchmarks: issue 5's one benchmark command. All inputs come from the
 *  simulator (config/scenarios/clutter.yaml: the paper's 16 beacons plus 40 static hot spots and
 *  glints). Single thread: OpenCV's thread pool is switched off, AprilTag runs with nthreads 1.
 *  Timed frames are always in the steady state: the estimator has been fed WARM_UP frames of the
 *  approach first, and the counter "tracking" reports the share of timed frames in TRACKING.
 *  After the benchmarks a summary table with the medians and the ratios is printed.
 *
 *  Extra flag (not Google Benchmark's): --alloc_trace prints the call stacks of every heap
 *  allocation made by processImage over 50 steady-state frames, then exits.
 */

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include "alloc_counter.hpp"
#include "apriltag_peer.hpp"
#include "beacon_landing/core/beacon_detector.hpp"
#include "beacon_landing/core/beacon_likelihood.hpp"
#include "beacon_landing/core/geometry.hpp"
#include "beacon_landing/core/motion_model.hpp"
#include "beacon_landing/core/nearest_light_field.hpp"
#include "beacon_landing/core/particle_set.hpp"
#include "sim_frames.hpp"
#include "straightforward.hpp"

using namespace beacon_landing;
using namespace beacon_landing::bench;

namespace {

constexpr const char* kScenario = "config/scenarios/clutter.yaml";
constexpr int kWarmUpFrames = 250;      // 10 s of the approach: the filter is tracking by then
constexpr double kRecordSeconds = 30.0; // frames 250..750 are the timed steady state
using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

/*! CPU time of this thread: on a shared machine it does not count the time other processes
 *  took the core away, which wall time does. Both are reported. */
double threadCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/*! Times one section: wall time becomes the iteration's (manual) time, CPU time is summed for
 *  the "cpu_us" counter (per iteration). */
class SectionTimer {
 public:
  void start() {
    cpu0_ = threadCpuSeconds();
    wall0_ = Clock::now();
  }
  void stop(benchmark::State& state) {
    const auto wall1 = Clock::now();
    cpu_ += threadCpuSeconds() - cpu0_;
    state.SetIterationTime(seconds(wall0_, wall1));
    ++n_;
  }
  void report(benchmark::State& state) const { state.counters["cpu_us"] = n_ ? 1e6 * cpu_ / n_ : 0.0; }

 private:
  double cpu0_ = 0.0, cpu_ = 0.0;
  Clock::time_point wall0_;
  long n_ = 0;
};

std::shared_ptr<const Recording> recordingPtr(int width) {
  static std::map<int, std::shared_ptr<const Recording>> cache;
  auto& r = cache[width];
  if (!r) r = record(kScenario, width, width * 512 / 640, kRecordSeconds);
  return r;
}
const Recording& recording(int width) { return *recordingPtr(width); }

/*! One replay per (resolution, particle count), kept across repetitions: the warm-up is paid
 *  once, and again only when the recording runs out. */
Replay& replay(int width, int particles) {
  static std::map<std::pair<int, int>, std::unique_ptr<Replay>> cache;
  auto& r = cache[{width, particles}];
  if (!r) {
    r = std::make_unique<Replay>(recordingPtr(width), particles);
    r->warmUp(kWarmUpFrames);
  }
  return *r;
}

/*! The next steady-state frame of a replay (sensor events fed, processImage not yet called). */
int nextSteadyFrame(Replay* r) {
  int frame = r->advanceToNextFrame();
  if (frame < 0) {
    r->restart();
    r->warmUp(kWarmUpFrames);
    frame = r->advanceToNextFrame();
  }
  return frame;
}

GreyImageView viewOf(const cv::Mat& m, double stamp = 0.0) {
  GreyImageView v;
  v.data = m.data;
  v.width = m.cols;
  v.height = m.rows;
  v.step = m.step[0];
  v.stamp = stamp;
  return v;
}

// ---- (1) the detector alone -------------------------------------------------------------

void BM_Detector(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  const Recording& rec = recording(width);
  BeaconDetector detector(rec.config.detector);
  detector.reserve(rec.camera.width(), rec.camera.height());
  std::vector<Detection> detections;
  detections.reserve(1024);
  const int first = kWarmUpFrames, count = static_cast<int>(rec.frames.size()) - first;
  int k = 0;
  detector.detect(rec.view(first), &detections);  // first call outside the count
  std::uint64_t allocs = 0, lights = 0, frames = 0;
  SectionTimer timer;
  for (auto _ : state) {
    const GreyImageView view = rec.view(first + k);
    k = (k + 1) % count;
    const std::uint64_t a0 = allocationCount();
    timer.start();
    detector.detect(view, &detections);
    timer.stop(state);
    allocs += allocationCount() - a0;
    lights += detections.size();
    ++frames;
    benchmark::DoNotOptimize(detections.data());
  }
  state.counters["allocs_per_frame"] = static_cast<double>(allocs) / frames;
  state.counters["lights"] = static_cast<double>(lights) / frames;
  timer.report(state);
  state.SetLabel(std::to_string(rec.camera.width()) + "x" + std::to_string(rec.camera.height()) + " mono8");
}
BENCHMARK(BM_Detector)->Arg(640)->Arg(1280)->Unit(benchmark::kMicrosecond)->UseManualTime();

/*! A steady-state frame with \p n bright 3x3 speckles (peak 255) added at random places. */
const cv::Mat& speckledFrame(int n) {
  static std::map<int, cv::Mat> cache;
  cv::Mat& m = cache[n];
  if (m.empty()) {
    m = recording(640).frames[kWarmUpFrames].clone();
    std::mt19937 rng(static_cast<unsigned>(n));
    std::uniform_int_distribution<int> col(1, m.cols - 2), row(1, m.rows - 2);
    for (int i = 0; i < n; ++i) {
      const int c = col(rng), r = row(rng);
      for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc) {
          const int level = dr == 0 && dc == 0 ? 255 : (dr == 0 || dc == 0 ? 200 : 150);
          uchar& p = m.at<uchar>(r + dr, c + dc);
          p = std::max<uchar>(p, static_cast<uchar>(level));
        }
    }
  }
  return m;
}

void BM_DetectorSpeckles(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Recording& rec = recording(640);
  const cv::Mat& frame = speckledFrame(n);
  BeaconDetector detector(rec.config.detector);
  detector.reserve(frame.cols, frame.rows);
  std::vector<Detection> detections;
  detections.reserve(1024);
  const GreyImageView view = viewOf(frame);
  detector.detect(view, &detections);
  SectionTimer timer;
  for (auto _ : state) {
    timer.start();
    detector.detect(view, &detections);
    timer.stop(state);
    benchmark::DoNotOptimize(detections.data());
  }
  timer.report(state);
  state.counters["lights"] = static_cast<double>(detections.size());
  state.SetLabel("640x512 + " + std::to_string(n) + " speckles");
}
BENCHMARK(BM_DetectorSpeckles)->Arg(10)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond)->UseManualTime();

// ---- (2) the filter update alone, from the core's component classes ---------------------

/*! Prediction (MotionModel::predict), weighting (pixel->ideal of the lights, NearestLightField
 *  build, BeaconLikelihood::prepare + accumulate, ParticleSet::normalize) and resampling
 *  (resampleSystematic + moments + roughen, forced on every frame: the worst case) at N
 *  particles, as LandingEstimator's TRACKING path does them. The cloud starts around the truth
 *  with a tracking spread and then runs as a filter on its own; detection is done untimed.
 *  Times the whole update, or with \p weighting_only BeaconLikelihood::accumulate alone (with
 *  \p kernel) on the same steady-state clouds. */
void runFilter(benchmark::State& state, int n, BeaconLikelihood::Kernel kernel, bool weighting_only) {
  const Recording& rec = recording(640);
  const FilterConfig& fc = rec.config.filter;
  BeaconDetector detector(rec.config.detector);
  detector.reserve(rec.camera.width(), rec.camera.height());
  std::vector<Detection> detections;
  std::vector<Eigen::Vector2d> ideal;
  ideal.reserve(1024);
  NearestLightField field;
  ParticleSet particles;
  particles.resize(n);
  MotionModel motion(fc);
  BeaconLikelihood likelihood;
  likelihood.setBeacons(rec.config.runway.beacons);
  LikelihoodParameters lp;
  lp.p_px = fc.robust_p_px;
  lp.q = fc.robust_q;
  lp.gain = fc.likelihood_gain;
  lp.match_radius_px = fc.match_radius_px;
  lp.unexplained_light_cost = fc.unexplained_light_cost;
  FastRandom rng(7);
  const int first = kWarmUpFrames, count = static_cast<int>(rec.frames.size()) - first;
  int k = 0;
  auto ypr = [&](int frame) {
    return yawPitchRollFromRotation(rec.truth_orientation[static_cast<size_t>(frame)].toRotationMatrix());
  };
  auto seedCloud = [&](int frame) {
    const Eigen::Vector3d& p = rec.truth_position[static_cast<size_t>(frame)];
    const double yaw = ypr(frame).yaw;
    for (int i = 0; i < n; ++i) {
      particles.x[i] = p.x() + 2.0 * rng.gaussian();
      particles.y[i] = p.y() + 0.5 * rng.gaussian();
      particles.z[i] = p.z() + 0.5 * rng.gaussian();
      particles.yaw[i] = yaw + degToRad(0.3) * rng.gaussian();
      particles.track[i] = yaw + degToRad(0.5) * rng.gaussian();
      particles.climb[i] = degToRad(-3.0) + degToRad(0.3) * rng.gaussian();
      particles.speed[i] = 25.0 + 0.5 * rng.gaussian();
      particles.log_weight[i] = 0.0;
      particles.weight[i] = 1.0 / n;
    }
  };
  seedCloud(first);
  std::uint64_t allocs = 0, frames = 0;
  double ess_sum = 0.0;
  SectionTimer timer;
  for (auto _ : state) {
    const int frame = first + 1 + k;
    k = (k + 1) % (count - 1);
    if (k == 0) seedCloud(first);
    const YawPitchRoll now = ypr(frame), before = ypr(frame - 1);
    const double dt = rec.frame_stamps[static_cast<size_t>(frame)] - rec.frame_stamps[static_cast<size_t>(frame - 1)];
    detector.detect(rec.view(frame), &detections);  // untimed

    const std::uint64_t a0 = allocationCount();
    if (!weighting_only) timer.start();
    motion.predict(dt, wrapAngle(now.yaw - before.yaw), 1.0, &particles, &rng);
    ideal.clear();
    for (const Detection& d : detections) ideal.push_back(rec.camera.pixelToIdeal({d.u, d.v}));
    field.build(ideal, rec.camera.idealBoundsMin().x(), rec.camera.idealBoundsMin().y(),
                rec.camera.idealBoundsSize().x(), rec.camera.idealBoundsSize().y(), fc.max_distance_px);
    likelihood.prepare(rec.camera, rec.base_to_camera, now.roll, now.pitch);
    if (weighting_only) timer.start();
    likelihood.accumulate(field, lp, &particles, kernel);
    if (weighting_only) timer.stop(state);
    ess_sum += particles.normalize();
    const CloudMoments moments = particles.moments(fc.mode_radius_m);
    particles.resampleSystematic(&rng);
    motion.roughen(moments, &particles, &rng);
    if (!weighting_only) timer.stop(state);
    allocs += allocationCount() - a0;
    ++frames;
    benchmark::DoNotOptimize(particles.x.data());
  }
  if (!weighting_only) state.counters["allocs_per_frame"] = static_cast<double>(allocs) / frames;
  state.counters["ess_ratio"] = ess_sum / frames / n;
  timer.report(state);
}

void BM_FilterUpdate(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  runFilter(state, n, BeaconLikelihood::Kernel::kAuto, false);
  state.SetLabel(std::to_string(n) + " particles, predict+weight+resample");
}
BENCHMARK(BM_FilterUpdate)->Arg(500)->Arg(2000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond)->UseManualTime();

/*! The weighting alone, BeaconLikelihood::accumulate, in the filter of (2), with each of its
 *  kernels (0: the portable one, 1: AVX2; skipped where the CPU has none). */
void BM_BeaconScoring(benchmark::State& state) {
  const bool portable = state.range(0) == 0;
  const BeaconLikelihood::Kernel kernel = portable ? BeaconLikelihood::Kernel::kScalar : BeaconLikelihood::Kernel::kAvx2;
  if (!BeaconLikelihood::kernelAvailable(kernel)) {
    state.SkipWithError("the CPU does not run this kernel");
    return;
  }
  const int n = static_cast<int>(state.range(1));
  runFilter(state, n, kernel, true);
  state.SetLabel(std::string(portable ? "portable" : "AVX2") + " kernel, " + std::to_string(n) + " particles, accumulate");
}
BENCHMARK(BM_BeaconScoring)
    ->Args({0, 2000})
    ->Args({1, 2000})
    ->Args({0, 100000})
    ->Args({1, 100000})
    ->Unit(benchmark::kMicrosecond)
    ->UseManualTime();

// ---- (3) the whole frame: LandingEstimator::processImage in TRACKING --------------------

void BM_WholeFrame(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  const int n = static_cast<int>(state.range(1));
  Replay& r = replay(width, n);
  FrameResult result;
  std::uint64_t allocs = 0, frames = 0, tracking = 0, accepted = 0;
  SectionTimer timer;
  for (auto _ : state) {
    const int frame = nextSteadyFrame(&r);  // sensor readings up to the frame: untimed
    const GreyImageView view = r.recording().view(frame);
    const std::uint64_t a0 = allocationCount();
    timer.start();
    const InputVerdict verdict = r.estimator().processImage(view, &result);
    timer.stop(state);
    allocs += allocationCount() - a0;
    ++frames;
    accepted += verdict == InputVerdict::kAccepted;
    tracking += result.state == EstimatorState::kTracking;
  }
  timer.report(state);
  state.counters["allocs_per_frame"] = static_cast<double>(allocs) / frames;
  state.counters["tracking"] = static_cast<double>(tracking) / frames;
  state.counters["accepted"] = static_cast<double>(accepted) / frames;
  state.SetLabel(std::to_string(width) + "x" + std::to_string(width * 512 / 640) + ", " + std::to_string(n) +
                 " particles, processImage");
}
BENCHMARK(BM_WholeFrame)
    ->Args({640, 2000})
    ->Args({640, 500})
    ->Args({640, 10000})
    ->Args({640, 100000})
    ->Args({1280, 2000})
    ->Unit(benchmark::kMicrosecond)
    ->UseManualTime();

// ---- (4) the straightforward implementation of the paper --------------------------------

/*! The straightforward implementation on a recording's camera, runway and parameters. */
Straightforward makeYardstick(const Recording& rec) {
  const CameraModel& cam = rec.camera;
  Eigen::Matrix3d k;
  k << cam.fx(), 0.0, cam.cx(), 0.0, cam.fy(), cam.cy(), 0.0, 0.0, 1.0;
  return Straightforward(k, rec.base_to_camera, rec.config.runway.beacons, rec.config.detector.window_px,
                         rec.config.detector.k_sigma, rec.config.filter.robust_p_px, rec.config.filter.max_distance_px);
}

/*! The yardstick's particles for \p frame: around the truth with a tracking spread. */
YawPitchRoll scatterAroundTruth(const Recording& rec, int frame, FastRandom* rng,
                                std::vector<StraightforwardParticle>* particles) {
  const Eigen::Vector3d& p = rec.truth_position[static_cast<size_t>(frame)];
  const YawPitchRoll a = yawPitchRollFromRotation(rec.truth_orientation[static_cast<size_t>(frame)].toRotationMatrix());
  for (auto& q : *particles)
    q = {p.x() + 2.0 * rng->gaussian(), p.y() + 0.5 * rng->gaussian(), p.z() + 0.5 * rng->gaussian(),
         a.yaw + degToRad(0.3) * rng->gaussian()};
  return a;
}

void BM_Straightforward(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Recording& rec = recording(640);
  Straightforward yardstick = makeYardstick(rec);
  const int first = kWarmUpFrames, count = static_cast<int>(rec.frames.size()) - first;
  std::vector<StraightforwardParticle> particles(static_cast<size_t>(n));
  std::vector<double> log_weights;
  FastRandom rng(3);
  int k_frame = 0;
  std::uint64_t lights = 0, frames = 0;
  SectionTimer timer;
  for (auto _ : state) {
    const int frame = first + k_frame;
    k_frame = (k_frame + 1) % count;
    // The same frames as (3) (untimed: the particles).
    const YawPitchRoll a = scatterAroundTruth(rec, frame, &rng, &particles);
    timer.start();
    lights += static_cast<std::uint64_t>(yardstick.process(rec.frames[static_cast<size_t>(frame)], a.roll, a.pitch, particles, &log_weights));
    timer.stop(state);
    ++frames;
    benchmark::DoNotOptimize(log_weights.data());
  }
  timer.report(state);
  state.counters["lights"] = static_cast<double>(lights) / frames;
  state.SetLabel("640x512, " + std::to_string(n) + " particles, boxFilter+dilate+distanceTransform+lookups");
}
BENCHMARK(BM_Straightforward)->Arg(2000)->Unit(benchmark::kMicrosecond)->UseManualTime();

// ---- (5) the peer: AprilTag 3 --------------------------------------------------------------

/*! A simulator frame with tag 7 (150 px) drawn into it; false, and \p state skipped with the
 *  reason, when the peer does not find exactly that tag (its timing would mean nothing). */
bool tagFrame(AprilTagPeer* peer, cv::Mat* frame, benchmark::State* state) {
  *frame = recording(640).frames[kWarmUpFrames].clone();
  const int size = 150;
  peer->renderTag(7, size, (frame->cols - size) / 2 + 60, (frame->rows - size) / 2 - 40, frame);
  int id = -1;
  const int found = peer->detect(*frame, &id);
  if (found == 1 && id == 7) return true;
  state->SkipWithError(("AprilTag found " + std::to_string(found) + " tags (id " + std::to_string(id) +
                        "), expected exactly tag 7")
                           .c_str());
  return false;
}

void BM_AprilTag(benchmark::State& state) {
  AprilTagPeer peer;
  cv::Mat frame;
  if (!tagFrame(&peer, &frame, &state)) return;
  int detected = 0;
  SectionTimer timer;
  for (auto _ : state) {
    timer.start();
    detected = peer.detect(frame);
    timer.stop(state);
  }
  timer.report(state);
  state.counters["tags"] = detected;
  state.SetLabel("640x512, tag36h11 id 7 at 150 px, default settings, 1 thread");
}
BENCHMARK(BM_AprilTag)->Unit(benchmark::kMicrosecond)->UseManualTime();

// ---- (3)/(4) and (3)/(5) interleaved --------------------------------------------------------

/*! Each iteration times one whole frame (3), the straightforward way on the same frame (4) and
 *  one AprilTag detection (5), back to back, and keeps the two ratios of that iteration. The
 *  medians of the per-iteration ratios hold even when the machine's speed changes during the
 *  run, which the ratio of separately measured medians does not. Each one's median time is kept
 *  too: here the whole frame starts with the caches that the other two have filled, and takes
 *  longer than in (3). */
void BM_InterleavedRatios(benchmark::State& state) {
  Replay& r = replay(640, 2000);
  const Recording& rec = recording(640);
  Straightforward yardstick = makeYardstick(rec);
  AprilTagPeer peer;
  cv::Mat tag_frame;
  if (!tagFrame(&peer, &tag_frame, &state)) return;
  std::vector<StraightforwardParticle> particles(2000);
  std::vector<double> log_weights;
  FastRandom rng(3);
  FrameResult result;
  std::vector<double> to_straightforward, to_apriltag, whole_frame_us, straightforward_us, apriltag_us;
  for (auto _ : state) {
    const int frame = nextSteadyFrame(&r);
    const YawPitchRoll a = scatterAroundTruth(rec, frame, &rng, &particles);
    const GreyImageView view = r.recording().view(frame);
    const auto t0 = Clock::now();
    r.estimator().processImage(view, &result);
    const auto t1 = Clock::now();
    yardstick.process(rec.frames[static_cast<size_t>(frame)], a.roll, a.pitch, particles, &log_weights);
    const auto t2 = Clock::now();
    peer.detect(tag_frame);
    const auto t3 = Clock::now();
    benchmark::DoNotOptimize(log_weights.data());
    const double ours = seconds(t0, t1);
    to_straightforward.push_back(seconds(t1, t2) / ours);
    to_apriltag.push_back(seconds(t2, t3) / ours);
    whole_frame_us.push_back(1e6 * ours);
    straightforward_us.push_back(1e6 * seconds(t1, t2));
    apriltag_us.push_back(1e6 * seconds(t2, t3));
    state.SetIterationTime(seconds(t0, t3));
  }
  auto median = [](std::vector<double>* v) {
    if (v->empty()) return 0.0;
    std::nth_element(v->begin(), v->begin() + static_cast<long>(v->size() / 2), v->end());
    return (*v)[v->size() / 2];
  };
  state.counters["x_straightforward"] = median(&to_straightforward);
  state.counters["x_apriltag"] = median(&to_apriltag);
  state.counters["whole_frame_us"] = median(&whole_frame_us);
  state.counters["straightforward_us"] = median(&straightforward_us);
  state.counters["apriltag_us"] = median(&apriltag_us);
  state.SetLabel("per iteration: (4)/(3) and (5)/(3), medians");
}
BENCHMARK(BM_InterleavedRatios)->Unit(benchmark::kMicrosecond)->UseManualTime();

// ---- summary ---------------------------------------------------------------------------------

class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  // Colours only on a terminal: the table is meant to be pasted.
  SummaryReporter() : ConsoleReporter(isatty(fileno(stdout)) ? OO_ColorTabular : OO_Tabular) {}
  struct Entry {
    double real_us = 0.0;
    std::map<std::string, double> counters;
  };
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.error_occurred) {
        errors_.push_back(run.benchmark_name() + ": " + run.error_message);
        continue;
      }
      const bool median = run.run_type == Run::RT_Aggregate && run.aggregate_name == "median";
      const bool single = run.run_type == Run::RT_Iteration && run.repetitions <= 1;
      if (!median && !single) continue;
      Entry e;
      e.real_us = run.GetAdjustedRealTime() * multiplier(run.time_unit);
      for (const auto& c : run.counters) e.counters[c.first] = c.second.value;
      entries_[run.run_name.str()] = e;
    }
    ConsoleReporter::ReportRuns(runs);
  }

  void printSummary() const {
    std::printf("\n==== beacon_landing benchmark summary (medians, 1 thread; %s) ====\n",
                "inputs: simulator, clutter.yaml = 16 beacons + 40 hot spots + glints");
    std::printf("%-4s %-64s %12s %12s %9s\n", "", "what is timed", "wall median", "cpu median", "allocs/fr");
    auto row = [&](const char* tag, const std::string& key, const std::string& what) {
      auto it = entries_.find(key);
      if (it == entries_.end()) {
        std::printf("%-4s %-64s %12s\n", tag, what.c_str(), "(not run)");
        return;
      }
      const auto a = it->second.counters.find("allocs_per_frame");
      char allocs[32] = "-";
      if (a != it->second.counters.end()) std::snprintf(allocs, sizeof allocs, "%.2f", a->second);
      std::printf("%-4s %-64s %9.1f us %9.1f us %9s\n", tag, what.c_str(), it->second.real_us, cpu(key), allocs);
    };
    row("(1)", "BM_Detector/640/manual_time", "detector alone, 640x512 mono8");
    row("(1)", "BM_Detector/1280/manual_time", "detector alone, 1280x1024 mono8");
    for (int n : {10, 100, 1000, 10000})
      row("(1)", "BM_DetectorSpeckles/" + std::to_string(n) + "/manual_time",
          "detector, 640x512 + " + std::to_string(n) + " bright speckles");
    for (int n : {500, 2000, 10000, 100000})
      row("(2)", "BM_FilterUpdate/" + std::to_string(n) + "/manual_time",
          "filter update (predict+weight+resample), " + std::to_string(n) + " particles");
    for (int n : {2000, 100000})
      for (int kernel : {0, 1})
        row("(2w)", "BM_BeaconScoring/" + std::to_string(kernel) + "/" + std::to_string(n) + "/manual_time",
            std::string("weighting alone (accumulate), ") + (kernel == 0 ? "portable" : "AVX2") + " kernel, " +
                std::to_string(n) + " p.");
    for (int n : {500, 10000, 100000})
      row("(2')", "BM_WholeFrame/640/" + std::to_string(n) + "/manual_time",
          "processImage 640x512, " + std::to_string(n) + " particles, TRACKING");
    row("(3)", "BM_WholeFrame/640/2000/manual_time", "WHOLE FRAME: processImage 640x512, 2000 particles, TRACKING");
    row("(3')", "BM_WholeFrame/1280/2000/manual_time", "whole frame: processImage 1280x1024, 2000 particles");
    row("(4)", "BM_Straightforward/2000/manual_time", "straightforward paper (boxFilter, distanceTransform), 2000 p.");
    row("(5)", "BM_AprilTag/manual_time", "AprilTag 3 tag36h11, 640x512, one tag, defaults");

    const char* k3 = "BM_WholeFrame/640/2000/manual_time";
    const char* k4 = "BM_Straightforward/2000/manual_time";
    const char* k5 = "BM_AprilTag/manual_time";
    const double t3 = time(k3), t4 = time(k4), t5 = time(k5);
    if (t3 > 0 && t4 > 0)
      std::printf("ratio (3)/(4) = %.3f wall, %.3f cpu  (whole frame %.1fx faster than the straightforward way; issue: >= 6x)\n",
                  t3 / t4, cpu(k3) / cpu(k4), t4 / t3);
    if (t3 > 0 && t5 > 0)
      std::printf("ratio (3)/(5) = %.3f wall, %.3f cpu  (whole frame %.1fx faster than AprilTag; issue: >= 5x)\n",
                  t3 / t5, cpu(k3) / cpu(k5), t5 / t3);
    double lo = 1e300, hi = 0.0, clo = 1e300, chi = 0.0;
    for (int n : {10, 100, 1000, 10000}) {
      const std::string key = "BM_DetectorSpeckles/" + std::to_string(n) + "/manual_time";
      if (time(key) <= 0) continue;
      lo = std::min(lo, time(key));
      hi = std::max(hi, time(key));
      clo = std::min(clo, cpu(key));
      chi = std::max(chi, cpu(key));
    }
    auto in = entries_.find("BM_InterleavedRatios/manual_time");
    if (in != entries_.end() && in->second.counters.count("x_straightforward")) {
      const auto& c = in->second.counters;
      std::printf("interleaved, per iteration: whole frame %.1fx faster than the straightforward way, %.1fx than AprilTag (medians)\n",
                  c.at("x_straightforward"), c.at("x_apriltag"));
      std::printf("interleaved, medians: whole frame %.1f us, straightforward %.1f us, AprilTag %.1f us\n",
                  c.at("whole_frame_us"), c.at("straightforward_us"), c.at("apriltag_us"));
    }
    if (hi > 0) std::printf("detector under 10..10000 speckles: max/min = %.2fx wall, %.2fx cpu (issue: < 2x)\n", hi / lo, chi / clo);
    auto tr = entries_.find("BM_WholeFrame/640/2000/manual_time");
    if (tr != entries_.end() && tr->second.counters.count("tracking"))
      std::printf("(3) share of timed frames in TRACKING: %.3f\n", tr->second.counters.at("tracking"));
    for (const std::string& e : errors_) std::printf("ERROR %s\n", e.c_str());
    std::printf("note: a shared 2-core machine (other jobs running): medians of repetitions, still noisy;\n      wall includes time the core was taken away, cpu (thread CPU time) does not.\n");
  }

 private:
  static double multiplier(benchmark::TimeUnit unit) {
    switch (unit) {
      case benchmark::kNanosecond: return 1e-3;
      case benchmark::kMicrosecond: return 1.0;
      case benchmark::kMillisecond: return 1e3;
      default: return 1e6;
    }
  }
  double cpu(const std::string& key) const {
    auto it = entries_.find(key);
    if (it == entries_.end()) return -1.0;
    auto c = it->second.counters.find("cpu_us");
    return c == it->second.counters.end() ? -1.0 : c->second;
  }
  double time(const std::string& key) const {
    auto it = entries_.find(key);
    return it == entries_.end() ? -1.0 : it->second.real_us;
  }
  std::map<std::string, Entry> entries_;
  std::vector<std::string> errors_;
};

int allocationTrace() {
  Replay& r = replay(640, 2000);
  FrameResult result;
  const int frames = 50;
  int tracking = 0;
  setAllocationTracing(false);
  for (int i = 0; i < frames; ++i) {
    const int frame = nextSteadyFrame(&r);
    const GreyImageView view = r.recording().view(frame);
    setAllocationTracing(true);
    r.estimator().processImage(view, &result);
    setAllocationTracing(false);
    tracking += result.state == EstimatorState::kTracking;
  }
  std::fprintf(stderr, "steady state: %d of %d frames in TRACKING, 640x512, 2000 particles\n", tracking, frames);
  printAllocationTraces(frames);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(0);  // OpenCV sequential: the one-thread numbers are the ones that count
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--alloc_trace") == 0) return allocationTrace();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  SummaryReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.printSummary();
  benchmark::Shutdown();
  return 0;
}
