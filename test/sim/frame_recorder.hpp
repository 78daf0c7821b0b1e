#pragma once
// Base of the simulator tests' sinks that judge each frame against the truth: the other sensors
// are ignored, the frame's truth is kept, and the closed loop that runs the estimator is at hand.

#include <vector>

#include "beacon_landing/sim/closed_loop_exposure.hpp"

namespace beacon_landing {
namespace sim {
namespace test {

class FrameRecorder : public SimulationSink {
 public:
  void setLoop(const ClosedLoopExposure* loop) { loop_ = loop; }
  void onStaticTransforms(double, const std::vector<StaticTransform>&) override {}
  void onImu(double, const ImuReading&) override {}
  void onRange(double, const RangeReading&) override {}
  void onMagneticField(double, const MagneticReading&) override {}
  void onGroundTruth(double, const TrajectoryState& truth) override { truth_ = truth; }

 protected:
  const ClosedLoopExposure* loop_ = nullptr;
  TrajectoryState truth_;  // of the frame being judged (the truth comes first at each stamp)
};

}  // namespace test
}  // namespace sim
}  // namespace beacon_landing
