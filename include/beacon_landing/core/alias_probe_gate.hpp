#pragma once
/*! \file alias_probe_gate.hpp
 *  Whether the particle filter may probe along the runway for its layout's aliases
 *  (MotionModel::injectAlongRunway), which it does until a lock has held for
 *  filter/injection_confirm_s: not after the loss of a lock that the alias watch had verified,
 *  while the coasting cloud stays clear of the aliases along the runway (3 sigma towards each
 *  under half its shift): the coast tells them apart, and a probe could
 *  only win the lottery of a stretch where the layout's ends are out of view (faults_blackout
 *  seed 3 re-acquired the truth, the watch starting over gave the aliases 0.67 at 200 m, and
 *  3.4 s on a probe carried the cloud one spacing on for good). A lock never verified is probed
 *  as before: a probe is how a lock one spacing off finds the truth. ROS-free.
 */

#include <Eigen/Core>
#include <vector>

namespace beacon_landing {

class AliasProbeGate {
 public:
  static constexpr double kAlongRunwaySlope = 0.1;  // |dy| / |dx| of an alias along the runway

  /*! A new prior: nothing verified. */
  void reset() { lock_verified_ = lost_verified_lock_ = false; }
  /*! A tracked frame on which the alias watch ruled the aliases out. */
  void lockVerified() { lock_verified_ = true; }
  /*! The lock is lost: whether it was verified carries into the coast and the next lock. */
  void lockLost();

  /*! Whether a frame that would probe may: the cloud's horizontal \p position_covariance
   *  (runway x-y, m^2), the layout's \p aliases. Only the aliases along the runway (within
   *  kAlongRunwaySlope of its axis) count: the probes jump along it and reach no other (the
   *  swap of two rows 24 m apart, say); without one the probes are allowed. */
  bool allows(const Eigen::Matrix2d& position_covariance, const std::vector<Eigen::Vector2d>& aliases);

 private:
  bool lock_verified_ = false;       // the current lock's aliases were ruled out
  bool lost_verified_lock_ = false;  // so were the last lost lock's, and the coast is clear of them
};

}  // namespace beacon_landing
