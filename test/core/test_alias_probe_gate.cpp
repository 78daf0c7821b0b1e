// AliasProbeGate: no alias probes after the loss of a verified lock while the coast stays clear.
#include <gtest/gtest.h>

#include "beacon_landing/core/alias_monitor.hpp"
#include "beacon_landing/core/alias_probe_gate.hpp"
#include "beacon_landing/core/geometry.hpp"
#include "synthetic_scene.hpp"

namespace beacon_landing {
namespace {

class AliasProbeGateTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_FALSE(aliases_.empty());
    gate_.lockVerified();
    gate_.lockLost();
  }

  static Eigen::Matrix2d cloudOf(double sigma_along_m, double sigma_across_m) {
    return Eigen::Vector2d(sigma_along_m * sigma_along_m, sigma_across_m * sigma_across_m).asDiagonal();
  }

  // +-1, +-2, +-3 spacings of 100 m along the runway and the swap of the rows, 24 m across.
  std::vector<Eigen::Vector2d> aliases_ = findLayoutAliases(test::makeRunway().beacons, 1.0, 0.5, 8);
  AliasProbeGate gate_;  // a verified lock, lost
};

TEST_F(AliasProbeGateTest, AVerifiedLockLostIsNotProbedWhileTheCoastIsClear) {
  EXPECT_FALSE(gate_.allows(cloudOf(5.0, 5.0), aliases_));
  EXPECT_FALSE(gate_.allows(cloudOf(16.0, 5.0), aliases_)) << "3 sigma 48 m, under half of 100 m";
  // The probes jump along the runway: a cloud wide across it, as far as the swap of the rows,
  // still tells the along-runway aliases apart.
  EXPECT_FALSE(gate_.allows(cloudOf(5.0, 30.0), aliases_));
  // 17 m along a line 30 deg off the runway: 14.7 m towards the aliases.
  const Eigen::Matrix2d turn = Eigen::Rotation2Dd(degToRad(30.0)).toRotationMatrix();
  EXPECT_FALSE(gate_.allows(turn * cloudOf(17.0, 1.0) * turn.transpose(), aliases_));
}

TEST_F(AliasProbeGateTest, ACoastSpreadTowardsAnAliasIsProbedFromThenOn) {
  EXPECT_TRUE(gate_.allows(cloudOf(17.0, 1.0), aliases_)) << "3 sigma 51 m, beyond half of 100 m";
  EXPECT_TRUE(gate_.allows(cloudOf(5.0, 5.0), aliases_)) << "however tight the cloud becomes again";
}

TEST_F(AliasProbeGateTest, ALockNeverVerifiedIsProbed) {
  gate_.lockLost();  // re-acquired, lost again before the watch ruled anything out
  EXPECT_TRUE(gate_.allows(cloudOf(5.0, 5.0), aliases_)) << "that lock may be the alias";
  AliasProbeGate fresh;
  EXPECT_TRUE(fresh.allows(cloudOf(5.0, 5.0), aliases_)) << "acquiring from the prior";
  fresh.lockVerified();
  EXPECT_TRUE(fresh.allows(cloudOf(5.0, 5.0), aliases_)) << "locked: the confirmation window decides";
}

TEST_F(AliasProbeGateTest, ANewPriorForgetsTheVerifiedLock) {
  gate_.reset();
  EXPECT_TRUE(gate_.allows(cloudOf(5.0, 5.0), aliases_));
}

// The rule is about the aliases the probes could carry the cloud to; a layout without any along
// the runway is probed as before.
TEST_F(AliasProbeGateTest, WithoutAliasesAlongTheRunwayTheProbesAreAllowed) {
  EXPECT_TRUE(gate_.allows(cloudOf(5.0, 5.0), {}));
  EXPECT_TRUE(gate_.allows(cloudOf(5.0, 5.0), {Eigen::Vector2d(0.0, 24.0)}));
}

}  // namespace
}  // namespace beacon_landing
