// Issue 5: no heap allocation per frame in steady state. Links bench/alloc_counter.cpp, the
// benchmark's counting operator new, and counts the allocations made inside
// LandingEstimator::processImage while the filter tracks a synthetic approach. Everything else
// (rendering, IMU and altimeter input) happens outside the counted window.

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "alloc_counter.hpp"
#include "beacon_landing/core/landing_estimator.hpp"
#include "synthetic_scene.hpp"

using namespace beacon_landing;

namespace {

constexpr double kStartDistance = 600.0;
constexpr double kFramePeriod = 0.04;
constexpr int kCountedFrames = 100;

TEST(SteadyState, ProcessImageDoesNotAllocateWhileTracking) {
  const test::TruthPose start = test::approachPose(0.0, kStartDistance);
  EstimatorConfig config;
  config.runway = test::makeRunway();
  config.prior.x = start.position.x() + 30.0;
  config.prior.y = start.position.y() - 20.0;
  config.prior.z = start.position.z() + 3.0;
  config.prior.yaw_rad = start.yaw + degToRad(1.0);
  LandingEstimator estimator(config);
  const CameraModel camera = test::makeCamera(true);
  const Eigen::Isometry3d base_to_camera = test::makeBaseToCamera();
  std::string error;
  ASSERT_TRUE(estimator.setCamera(camera, base_to_camera, &error)) << error;
  const Eigen::Matrix3d enu_from_runway = enuToRunwayRotation(config.runway.azimuth_rad).transpose();
  std::mt19937 rng(5);
  int counted_frames = 0;
  std::uint64_t allocations = 0;
  FrameResult result;
  // Buffers sized by the number of lights (the field's, the refiner's) grow to the largest
  // count seen, once; the steady state is the same approach flown again after reset().
  for (int pass = 0; pass < 2; ++pass) {
    estimator.reset();
    const double t0 = 50.0 + 100.0 * pass;
    int imu_tick = 0, tracking_frames = 0;
    for (double t = 0.0; t < 20.0 && counted_frames < kCountedFrames; t += kFramePeriod) {
      for (; imu_tick * 0.01 <= t + 1e-9; ++imu_tick) {
        const test::TruthPose p = test::approachPose(imu_tick * 0.01, kStartDistance);
        ImuSample s;
        s.stamp = t0 + imu_tick * 0.01;
        s.orientation_enu_base = Eigen::Quaterniond(enu_from_runway * p.rotation());
        estimator.addImu(s);
      }
      const test::TruthPose truth = test::approachPose(t, kStartDistance);
      const cv::Mat image = test::renderDots(camera, base_to_camera, config.runway, truth, &rng);
      const GreyImageView view{image.data, image.cols, image.rows, image.step, 8, t0 + t};
      // The first frames of a lock still use the acquisition path; count after them.
      const bool counted = pass == 1 && tracking_frames >= 25;
      const std::uint64_t before = bench::allocationCount();
      bench::setAllocationTracing(counted);
      ASSERT_EQ(estimator.processImage(view, &result), InputVerdict::kAccepted);
      bench::setAllocationTracing(false);
      const std::uint64_t made = bench::allocationCount() - before;
      tracking_frames = result.state == EstimatorState::kTracking ? tracking_frames + 1 : 0;
      if (counted && result.state == EstimatorState::kTracking) {
        allocations += made;
        ++counted_frames;
      }
    }
  }
  ASSERT_EQ(counted_frames, kCountedFrames) << "the filter did not track long enough to count";
  EXPECT_EQ(allocations, 0u) << "heap allocations in " << counted_frames << " steady-state frames";
  if (allocations > 0) bench::printAllocationTraces(counted_frames);  // where, on stderr
}

TEST(SteadyState, TheCounterSeesAnAllocation) {
  // A volatile sink: the compiler may not elide an allocation whose pointer escapes.
  static std::vector<int>* volatile sink = nullptr;
  const std::uint64_t before = bench::allocationCount();
  sink = new std::vector<int>(1000);
  const std::uint64_t after = bench::allocationCount();
  delete sink;
  EXPECT_GE(after - before, 2u);  // the vector object and its buffer
}

}  // namespace
