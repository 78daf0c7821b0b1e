// Measures the detector's centroid noise on the simulator's images: the sigma the Cramer-Rao
// bound of eval/cramer_rao.hpp uses (kMeasuredCentroidSigmaPx).
//
// Method: the default scenario (its camera, scene, noise, turbulence and haze) is simulated for
// seed 1 and 2. At every camera frame the core's BeaconDetector (default DetectorConfig, as in
// config/landing_estimator.yaml) runs on the rendered image; each lit beacon in front of the
// camera is projected with the truth pose and the exact camera (CameraModel::projectToPixel, raw
// pixels) and paired with the nearest detection within 2 px, when that detection is not nearer
// another beacon. The error detection - projection is collected per range bin; the table prints
// per bin the count, the mean (bias) and the standard deviation per axis, and the RMS over both
// axes. The single representative value is the per-axis standard deviation over all pairs.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "beacon_landing/core/beacon_detector.hpp"
#include "beacon_landing/eval/cramer_rao.hpp"
#include "beacon_landing/sim/scenario.hpp"
#include "beacon_landing/sim/simulation_run.hpp"

namespace beacon_landing {
namespace eval {
namespace {

struct Moments {
  long n = 0;
  double su = 0, sv = 0, suu = 0, svv = 0;
  void add(const Eigen::Vector2d& e) {
    ++n;
    su += e.x();
    sv += e.y();
    suu += e.x() * e.x();
    svv += e.y() * e.y();
  }
  double meanU() const { return su / n; }
  double meanV() const { return sv / n; }
  double stdU() const { return std::sqrt(std::max(0.0, suu / n - meanU() * meanU())); }
  double stdV() const { return std::sqrt(std::max(0.0, svv / n - meanV() * meanV())); }
  double perAxisStd() const { return std::sqrt(0.5 * (stdU() * stdU() + stdV() * stdV())); }
  double rmsPerAxis() const { return std::sqrt(0.5 * (suu + svv) / n); }
};

const std::array<double, 6> kRangeEdges = {{0.0, 30.0, 100.0, 300.0, 600.0, 1200.0}};

class MeasuringSink : public sim::SimulationSink {
 public:
  MeasuringSink(const sim::SimulationRun& run, const Eigen::Isometry3d& base_from_camera)
      : run_(run), base_from_camera_(base_from_camera), detector_(DetectorConfig()) {
    detector_.reserve(run.camera().width(), run.camera().height());
    bins_.resize(kRangeEdges.size() - 1);
  }

  void onStaticTransforms(double, const std::vector<sim::StaticTransform>&) override {}
  void onImu(double, const sim::ImuReading&) override {}
  void onRange(double, const sim::RangeReading&) override {}
  void onMagneticField(double, const sim::MagneticReading&) override {}
  void onGroundTruth(double stamp, const sim::TrajectoryState& truth) override {
    truth_stamp_ = stamp;
    truth_ = truth;
  }

  void onImage(double stamp, const cv::Mat& image, const CameraModel& camera) override {
    ASSERT_EQ(stamp, truth_stamp_);
    GreyImageView view;
    view.data = image.data;
    view.width = image.cols;
    view.height = image.rows;
    view.step = image.step;
    view.bits_per_pixel = image.elemSize() == 1 ? 8 : 16;
    view.stamp = stamp;
    detector_.detect(view, &detections_);

    Eigen::Isometry3d runway_from_base = Eigen::Isometry3d::Identity();
    runway_from_base.linear() = truth_.orientation.toRotationMatrix();
    runway_from_base.translation() = truth_.position;
    const Eigen::Isometry3d camera_from_runway = (runway_from_base * base_from_camera_).inverse();
    std::vector<Eigen::Vector2d> projected;
    std::vector<double> ranges;
    for (const sim::PointSource& beacon : run_.litBeacons()) {
      const Eigen::Vector3d p = camera_from_runway * beacon.position;
      if (p.z() <= 1.0) continue;
      projected.push_back(camera.projectToPixel(p));
      ranges.push_back(p.norm());
    }
    for (size_t b = 0; b < projected.size(); ++b) {
      const Eigen::Vector2d& pb = projected[b];
      if (pb.x() < 2 || pb.y() < 2 || pb.x() > camera.width() - 3 || pb.y() > camera.height() - 3) continue;
      int best = -1;
      double best_d = 2.0;
      for (size_t d = 0; d < detections_.size(); ++d) {
        const double dist = (Eigen::Vector2d(detections_[d].u, detections_[d].v) - pb).norm();
        if (dist < best_d) {
          best_d = dist;
          best = static_cast<int>(d);
        }
      }
      if (best < 0) continue;
      const Eigen::Vector2d detection(detections_[best].u, detections_[best].v);
      bool nearer_other = false;
      for (size_t o = 0; o < projected.size(); ++o) {
        if (o != b && (projected[o] - detection).norm() < 2.0 * best_d + 3.0) nearer_other = true;
      }
      if (nearer_other) continue;  // two beacons close together: their blobs bias each other
      for (size_t bin = 0; bin + 1 < kRangeEdges.size(); ++bin) {
        if (ranges[b] >= kRangeEdges[bin] && ranges[b] < kRangeEdges[bin + 1]) {
          bins_[bin].add(detection - pb);
          all_.add(detection - pb);
        }
      }
    }
  }

  const std::vector<Moments>& bins() const { return bins_; }
  const Moments& all() const { return all_; }

 private:
  const sim::SimulationRun& run_;
  Eigen::Isometry3d base_from_camera_;
  BeaconDetector detector_;
  std::vector<Detection> detections_;
  double truth_stamp_ = -1.0;
  sim::TrajectoryState truth_;
  std::vector<Moments> bins_;
  Moments all_;
};

Eigen::Isometry3d baseFromCamera(const sim::SimulationRun& run) {
  for (const sim::StaticTransform& t : run.staticTransforms()) {
    if (t.child_frame == sim::FrameNames::kCamera) return t.base_from_child;
  }
  ADD_FAILURE() << "no camera transform";
  return Eigen::Isometry3d::Identity();
}

TEST(CentroidNoise, DefaultScenarioMeasuredSigmaMatchesTheBoundsConstant) {
  sim::Scenario scenario;
  std::string error;
  ASSERT_TRUE(sim::loadScenario(DEFAULT_SCENARIO, &scenario, &error)) << error;
  Moments total;
  std::vector<Moments> bins(kRangeEdges.size() - 1);
  for (std::uint64_t seed : {1u, 2u}) {
    std::unique_ptr<sim::SimulationRun> run = sim::SimulationRun::create(scenario, seed, &error);
    ASSERT_TRUE(run) << error;
    MeasuringSink sink(*run, baseFromCamera(*run));
    run->run(&sink);
    for (size_t b = 0; b < bins.size(); ++b) {
      const Moments& m = sink.bins()[b];
      bins[b].n += m.n;
      bins[b].su += m.su;
      bins[b].sv += m.sv;
      bins[b].suu += m.suu;
      bins[b].svv += m.svv;
    }
  }
  std::printf("centroid error of BeaconDetector on the default scenario (seeds 1, 2), raw pixels\n");
  std::printf("%-14s %7s %8s %8s %8s %8s %10s %10s\n", "range [m]", "pairs", "mean u", "mean v", "std u",
              "std v", "std/axis", "rms/axis");
  for (size_t b = 0; b < bins.size(); ++b) {
    const Moments& m = bins[b];
    total.n += m.n;
    total.su += m.su;
    total.sv += m.sv;
    total.suu += m.suu;
    total.svv += m.svv;
    if (m.n == 0) continue;
    std::printf("%5.0f - %-6.0f %7ld %8.3f %8.3f %8.3f %8.3f %10.3f %10.3f\n", kRangeEdges[b], kRangeEdges[b + 1],
                m.n, m.meanU(), m.meanV(), m.stdU(), m.stdV(), m.perAxisStd(), m.rmsPerAxis());
  }
  std::printf("%-14s %7ld %8.3f %8.3f %8.3f %8.3f %10.3f %10.3f\n", "all", total.n, total.meanU(), total.meanV(),
              total.stdU(), total.stdV(), total.perAxisStd(), total.rmsPerAxis());
  std::printf("kMeasuredCentroidSigmaPx = %.3f\n", kMeasuredCentroidSigmaPx);
  ASSERT_GT(total.n, 1000);
  // The constant the bound uses must stay the measured number: re-measure and update it when the
  // renderer or the detector changes.
  EXPECT_NEAR(total.perAxisStd(), kMeasuredCentroidSigmaPx, 0.25 * kMeasuredCentroidSigmaPx);
}

}  // namespace
}  // namespace eval
}  // namespace beacon_landing
