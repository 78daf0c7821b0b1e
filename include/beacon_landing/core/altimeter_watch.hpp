#pragma once
/*! \file altimeter_watch.hpp
 *  Whether the altimeter keeps disagreeing with the estimate. The filter weighs each reading
 *  through a robust mixture and the refinement leaves out one beyond 5 sigma + 1 m: a spike is
 *  an outlier, and so is every reading while the estimate itself stands metres off in height
 *  (far out a lock one spacing off along the runway sees the beacons at nearly the same angles
 *  from a height scaled with its range, and dead_beacons seed 8 tracked one 16 m low with fresh
 *  readings and a height sigma of 1 m for 8 s). A reading out of the gate now and then is the
 *  sensor's; most of a second's readings out of it, by the same amount, say the estimate or the
 *  sensor is wrong, and nothing here tells which: the published height sigma must reach the
 *  disagreement. ROS-free, no allocation.
 */

#include <array>

namespace beacon_landing {

class AltimeterWatch {
 public:
  /*! Readings looked back over: a second of a 25 Hz altimeter. */
  static constexpr int kWindow = 25;
  /*! The share of the window out of the gate that is no longer outliers (10 % outliers, the
   *  faults scenario's, stay far below it). */
  static constexpr double kMinDisagreeingShare = 0.8;

  void reset();

  /*! One reading: \p residual_m = reading - the range the estimate predicts, judged against the
   *  gate the refinement uses (altimeterOutlierGateM, 5 \p sigma_m + 1 m). */
  void add(double residual_m, double sigma_m);

  /*! The mean residual of the window's readings out of the gate when they are at least
   *  kMinDisagreeingShare of a full window, else 0, m. */
  double persistentDisagreement() const;

 private:
  std::array<double, kWindow> residuals_{};  // 0 for a reading within the gate
  int next_ = 0, count_ = 0;
};

}  // namespace beacon_landing
