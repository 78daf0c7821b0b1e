#include "beacon_landing/core/altimeter_watch.hpp"

#include <algorithm>
#include <cmath>

#include "beacon_landing/core/sensor_likelihoods.hpp"

namespace beacon_landing {

void AltimeterWatch::reset() {
  next_ = count_ = 0;
}

void AltimeterWatch::add(double residual_m, double sigma_m) {
  if (!std::isfinite(residual_m)) return;
  const bool outside = std::abs(residual_m) >= altimeterOutlierGateM(sigma_m);
  residuals_[static_cast<size_t>(next_)] = outside ? residual_m : 0.0;
  next_ = (next_ + 1) % kWindow;
  count_ = std::min(count_ + 1, kWindow);
}

double AltimeterWatch::persistentDisagreement() const {
  if (count_ < kWindow) return 0.0;
  int outside = 0;
  double sum = 0.0;
  for (const double r : residuals_) {
    outside += r != 0.0;
    sum += r;
  }
  return outside >= kMinDisagreeingShare * kWindow ? sum / outside : 0.0;
}

}  // namespace beacon_landing
