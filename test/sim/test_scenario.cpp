#include <gtest/gtest.h>

#include <string>

#include "beacon_landing/sim/scenario.hpp"
#include "beacon_landing/sim/simulation_run.hpp"

namespace beacon_landing {
namespace sim {
namespace {

const std::string kScenarioDir = std::string(BEACON_LANDING_SOURCE_DIR) + "/config/scenarios";

std::string loadError(const std::string& yaml) {
  Scenario scenario;
  std::string error;
  EXPECT_FALSE(loadScenarioFromString(yaml, ".", &scenario, &error)) << yaml;
  return error;
}

TEST(ScenarioLoader, EveryShippedScenarioLoadsAndCanBeSimulated) {
  const char* shipped[] = {"default", "ci_short", "crosswind", "crosswind_strong", "clutter", "dead_beacon", "dead_beacons",
                           "yaw_bias", "blinding", "long_approach", "distorted", "recorded_pseq1"};
  for (const std::string name : shipped) {
    const std::string path = kScenarioDir + "/" + name + ".yaml";
    Scenario scenario;
    std::string error;
    ASSERT_TRUE(loadScenario(path, &scenario, &error)) << error;
    EXPECT_EQ(scenario.name, name) << "name key should match the file name";
    std::unique_ptr<SimulationRun> run = SimulationRun::create(scenario, 1, &error);
    ASSERT_TRUE(run) << path << ": " << error;
    EXPECT_GT(run->trajectory().endTime(), 10.0) << path;
  }
}

TEST(ScenarioLoader, DefaultFileMatchesTheBuiltInDefaults) {
  Scenario from_file, built_in;
  std::string error;
  ASSERT_TRUE(loadScenario(kScenarioDir + "/default.yaml", &from_file, &error)) << error;
  EXPECT_EQ(from_file.beacons.positions, built_in.beacons.positions);
  EXPECT_EQ(from_file.approach.start_distance_m, built_in.approach.start_distance_m);
  EXPECT_EQ(from_file.camera.distortion, built_in.camera.distortion);
  EXPECT_EQ(from_file.camera.responsivity, built_in.camera.responsivity);
  EXPECT_EQ(from_file.imu.mount.rpy_deg, built_in.imu.mount.rpy_deg);
  EXPECT_EQ(from_file.magnetometer.hard_iron_t, built_in.magnetometer.hard_iron_t);
  EXPECT_EQ(from_file.scene.ground_texture_contrast, built_in.scene.ground_texture_contrast);
}

TEST(ScenarioLoader, OutOfRangeValueNamesItsKey) {
  EXPECT_EQ(loadError("approach: {glide_slope_deg: 20}"), "approach/glide_slope_deg must be in (0, 15]");
  EXPECT_EQ(loadError("approach: {glide_slope_deg: 0}"), "approach/glide_slope_deg must be in (0, 15]");
  EXPECT_NE(loadError("camera: {fx: -3}").find("camera/fx"), std::string::npos);
  EXPECT_NE(loadError("camera: {bits: 12}").find("camera/bits"), std::string::npos);
  EXPECT_NE(loadError("beacons: {dead_indices: [16]}").find("beacons/dead_indices"), std::string::npos);
  EXPECT_NE(loadError("faults: {blackout_intervals: [[5, 2]]}").find("faults/blackout_intervals"), std::string::npos);
}

TEST(ScenarioLoader, WrongTypeNamesItsKey) {
  EXPECT_EQ(loadError("camera: {width: wide}"), "camera/width must be an integer");
  EXPECT_NE(loadError("imu: {mount: {rpy_deg: [1, 2]}}").find("imu/mount/rpy_deg"), std::string::npos);
  EXPECT_NE(loadError("wind: 3").find("wind"), std::string::npos);
}

TEST(ScenarioLoader, UnknownKeysAreRejectedWithTheirPath) {
  EXPECT_EQ(loadError("camera: {fxx: 900}"), "unknown key 'camera/fxx'");
  EXPECT_EQ(loadError("approch: {glide_slope_deg: 3}"), "unknown key 'approch'");
  EXPECT_EQ(loadError("altimeter: {mount: {xyz: [0, 0, 0]}}"), "unknown key 'altimeter/mount/xyz'");
}

TEST(ScenarioLoader, ValidOverridesTakeEffect) {
  Scenario scenario;
  std::string error;
  ASSERT_TRUE(loadScenarioFromString("approach: {glide_slope_deg: 4.5}\nwind: {crosswind_mps: 6}", ".",
                                     &scenario, &error))
      << error;
  EXPECT_DOUBLE_EQ(scenario.approach.glide_slope_deg, 4.5);
  EXPECT_DOUBLE_EQ(scenario.wind.crosswind_mps, 6.0);
  EXPECT_DOUBLE_EQ(scenario.approach.airspeed_mps, 25.0);  // untouched keys keep their default
}

}  // namespace
}  // namespace sim
}  // namespace beacon_landing
