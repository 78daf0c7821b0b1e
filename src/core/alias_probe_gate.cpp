#include "beacon_landing/core/alias_probe_gate.hpp"

#include <cmath>

namespace beacon_landing {

void AliasProbeGate::lockLost() {
  lost_verified_lock_ = lock_verified_;
  lock_verified_ = false;
}

bool AliasProbeGate::allows(const Eigen::Matrix2d& position_covariance, const std::vector<Eigen::Vector2d>& aliases) {
  if (!lost_verified_lock_) return true;
  bool along_runway = false;
  for (const Eigen::Vector2d& shift : aliases) {
    if (std::abs(shift.y()) > kAlongRunwaySlope * std::abs(shift.x())) continue;
    along_runway = true;
    const double length = shift.norm();
    const double variance = shift.dot(position_covariance * shift) / (length * length);
    if (!(3.0 * std::sqrt(variance) < 0.5 * length)) {
      lost_verified_lock_ = false;  // spread towards an alias: the coast no longer tells them apart
      return true;
    }
  }
  // Without an alias along the runway the probes only search its flat far-out likelihood: on.
  return !along_runway;
}

}  // namespace beacon_landing
