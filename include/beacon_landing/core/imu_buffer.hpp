#pragma once
/*! \file imu_buffer.hpp
 *  Recent IMU samples in a fixed ring, so the attitude at an image's stamp can be interpolated
 *  (slerp) between the samples around it, or extrapolated a little with the gyro when the image
 *  is newer than the last sample. No allocation after construction.
 */

#include <vector>

#include "beacon_landing/core/sensor_samples.hpp"

namespace beacon_landing {

class ImuBuffer {
 public:
  explicit ImuBuffer(size_t capacity = 1024) : ring_(capacity) {}

  /*! False (sample dropped) when it is not newer than the newest sample. */
  bool add(const ImuSample& sample);
  void clear() { count_ = 0; }
  bool empty() const { return count_ == 0; }
  double newestStamp() const;

  /*! Attitude at \p stamp; false when the stamp is older than the buffer or more than
   *  \p max_extrapolation_s newer than the newest sample. */
  bool attitudeAt(double stamp, double max_extrapolation_s, ImuSample* out) const;

  /*! Mean specific force (base frame) of the samples stamped in (\p from, \p to]; false when
   *  there is none or one of them has no specific force. */
  bool meanSpecificForce(double from, double to, Eigen::Vector3d* mean_base) const;

 private:
  const ImuSample& at(size_t logical) const { return ring_[(head_ + logical) % ring_.size()]; }

  std::vector<ImuSample> ring_;
  size_t head_ = 0;   // index of the oldest sample
  size_t count_ = 0;
};

}  // namespace beacon_landing
