// Acquisition from 1000 m on the simulator's default approach (issue 4: converged within 5 s of
// the beacons becoming detectable, from the INS prior). There the lights pin the along-runway
// position only to metres and the cloud stays spread over tens of metres for seconds while it
// converges. When a spread cloud counted as a poor frame it was re-seeded from the prior every
// 0.4 s, and seed 3 stayed INITIALIZING for 8 s; the estimator must leave it to converge.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "beacon_landing/params/config_loader.hpp"
#include "beacon_landing/params/yaml_parameter_reader.hpp"
#include "beacon_landing/sim/closed_loop_exposure.hpp"
#include "beacon_landing/sim/estimator_params.hpp"
#include "frame_recorder.hpp"

namespace beacon_landing {
namespace sim {
namespace {

constexpr double kRunS = 8.0;
constexpr double kConvergenceBarS = 5.0;
constexpr double kConvergedM = 5.0;

/*! Per frame after the bar: whether the estimate was TRACKING and within kConvergedM. */
class ConvergenceRecorder : public test::FrameRecorder {
 public:
  void onImage(double stamp, const cv::Mat&, const CameraModel&) override {
    if (stamp - SimulationRun::kEpochS < kConvergenceBarS) return;
    ++frames_;
    const FrameResult* result = loop_->lastResult();
    if (result == nullptr || result->state != EstimatorState::kTracking) {
      ++not_tracking_;
      return;
    }
    const double error = (result->pose.position - truth_.position).norm();
    worst_error_m_ = std::max(worst_error_m_, error);
  }

  int frames() const { return frames_; }
  int notTracking() const { return not_tracking_; }
  double worstErrorM() const { return worst_error_m_; }

 private:
  int frames_ = 0, not_tracking_ = 0;
  double worst_error_m_ = 0.0;
};

TEST(Acquisition, ConvergesWithinFiveSecondsFromAThousandMetres) {
  Scenario scenario;
  std::string error;
  ASSERT_TRUE(loadScenario(std::string(BEACON_LANDING_SOURCE_DIR) + "/config/scenarios/default.yaml", &scenario, &error))
      << error;
  for (const std::uint64_t seed : {3u, 7u}) {
    std::unique_ptr<SimulationRun> run = SimulationRun::create(scenario, seed, &error);
    ASSERT_TRUE(run) << error;
    YamlParameterReader reader;
    EstimatorConfig estimator_config;
    ASSERT_TRUE(YamlParameterReader::fromString(estimatorParametersYaml(scenario, run->trajectory(), seed), "sim",
                                                &reader, &error) &&
                loadEstimatorConfig(reader, &estimator_config, &error))
        << error;
    ExposureConfig observe_only;
    observe_only.enabled = false;
    ConvergenceRecorder recorder;
    ClosedLoopExposure loop(run.get(), estimator_config, observe_only, &recorder);
    recorder.setLoop(&loop);
    run->run(&loop, kRunS);
    ASSERT_TRUE(loop.ok()) << loop.error();
    ASSERT_GT(recorder.frames(), 50);
    EXPECT_EQ(recorder.notTracking(), 0) << "seed " << seed << ": frames not TRACKING after " << kConvergenceBarS << " s";
    EXPECT_LT(recorder.worstErrorM(), kConvergedM) << "seed " << seed;
  }
}

}  // namespace
}  // namespace sim
}  // namespace beacon_landing
