#pragma once
/*! \file fuzz_messages.hpp
 *  Shared by the message fuzz harnesses: turns fuzzer bytes into sensor_msgs messages. Each
 *  message starts from the synthetic scene's consistent one (test/ros/synthetic_scene.hpp) so
 *  that deep code paths are reached, then the bytes overwrite some fields with hostile values:
 *  NaN, +-inf, huge, negative, zero, denormal, arbitrary doubles, wrong sizes, odd frame ids,
 *  arbitrary stamps.
 */

#include <fuzzer/FuzzedDataProvider.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/MagneticField.h>
#include <sensor_msgs/Range.h>
#include <sensor_msgs/image_encodings.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "../ros/synthetic_scene.hpp"

namespace beacon_landing {
namespace fuzz {

/*! Repeats \p bytes over \p data in whole copies (a per-byte loop is slow under the sanitizers
 *  and the fuzzer's instrumentation). */
inline void tile(const std::vector<std::uint8_t>& bytes, std::vector<std::uint8_t>* data) {
  if (bytes.empty()) return;
  for (std::size_t at = 0; at < data->size(); at += bytes.size()) {
    std::copy_n(bytes.begin(), std::min(bytes.size(), data->size() - at), data->begin() + at);
  }
}

inline double hostileDouble(FuzzedDataProvider& in) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  switch (in.ConsumeIntegralInRange<int>(0, 11)) {
    case 0: return std::numeric_limits<double>::quiet_NaN();
    case 1: return kInf;
    case 2: return -kInf;
    case 3: return 1e300;
    case 4: return -1e300;
    case 5: return -1.0;
    case 6: return 0.0;
    case 7: return std::numeric_limits<double>::denorm_min();
    case 8: return std::numeric_limits<double>::max();
    case 9: return in.ConsumeFloatingPointInRange<double>(-10.0, 10.0);
    default: return in.ConsumeFloatingPoint<double>();
  }
}

/*! Overwrites up to a few of \p fields (pointers into a message) with hostile values; often
 *  with a small perturbation instead, so nearly-valid values are explored too. */
inline void mutateDoubles(FuzzedDataProvider& in, const std::vector<double*>& fields) {
  const int count = in.ConsumeIntegralInRange<int>(0, 3);
  for (int i = 0; i < count && !fields.empty(); ++i) {
    double* field = fields[in.ConsumeIntegralInRange<std::size_t>(0, fields.size() - 1)];
    if (in.ConsumeBool()) {
      *field = hostileDouble(in);
    } else {
      *field *= in.ConsumeFloatingPointInRange<double>(0.9, 1.1);
    }
  }
}

inline std::string hostileFrame(FuzzedDataProvider& in, const std::string& good) {
  switch (in.ConsumeIntegralInRange<int>(0, 9)) {
    case 0: return "";
    case 1: return "/" + good;
    case 2: return "unknown_frame";
    case 3: return "base_link";
    case 4: return in.ConsumeRandomLengthString(32);
    default: return good;
  }
}

inline void mutateHeader(FuzzedDataProvider& in, std_msgs::Header* header, const std::string& good_frame) {
  header->frame_id = hostileFrame(in, good_frame);
  switch (in.ConsumeIntegralInRange<int>(0, 7)) {
    case 0: header->stamp = ros::Time(); break;  // zero
    case 1:
      header->stamp.sec = in.ConsumeIntegral<std::uint32_t>();
      header->stamp.nsec = in.ConsumeIntegral<std::uint32_t>();  // may exceed 1e9 (not normalised)
      break;
    case 2: header->stamp.sec -= in.ConsumeIntegralInRange<std::uint32_t>(0, 5); break;  // jump back
    case 3: header->stamp.sec += in.ConsumeIntegralInRange<std::uint32_t>(0, 5); break;  // future
    default: break;  // as the scene stamped it
  }
}

inline void mutate(FuzzedDataProvider& in, sensor_msgs::Imu* m) {
  mutateHeader(in, &m->header, m->header.frame_id);
  std::vector<double*> f = {&m->orientation.x, &m->orientation.y, &m->orientation.z, &m->orientation.w,
                            &m->angular_velocity.x, &m->angular_velocity.y, &m->angular_velocity.z,
                            &m->linear_acceleration.x, &m->linear_acceleration.y, &m->linear_acceleration.z};
  for (auto& v : m->orientation_covariance) f.push_back(&v);
  for (auto& v : m->angular_velocity_covariance) f.push_back(&v);
  for (auto& v : m->linear_acceleration_covariance) f.push_back(&v);
  mutateDoubles(in, f);
  if (in.ConsumeIntegralInRange<int>(0, 7) == 0) m->orientation_covariance[0] = -1.0;
}

inline void mutate(FuzzedDataProvider& in, sensor_msgs::Range* m) {
  mutateHeader(in, &m->header, m->header.frame_id);
  // Range fields are float32 in the message.
  double range = m->range, lo = m->min_range, hi = m->max_range, fov = m->field_of_view;
  mutateDoubles(in, {&range, &lo, &hi, &fov});
  m->range = static_cast<float>(range);
  m->min_range = static_cast<float>(lo);
  m->max_range = static_cast<float>(hi);
  m->field_of_view = static_cast<float>(fov);
  m->radiation_type = in.ConsumeIntegral<std::uint8_t>();
}

inline sensor_msgs::MagneticField magneticField(FuzzedDataProvider& in, const sensor_msgs::Imu& imu) {
  sensor_msgs::MagneticField m;
  m.header = imu.header;
  m.magnetic_field.x = 2e-5;  // roughly the Earth's field, tesla
  m.magnetic_field.y = 0.0;
  m.magnetic_field.z = -4e-5;
  mutateHeader(in, &m.header, imu.header.frame_id);
  std::vector<double*> f = {&m.magnetic_field.x, &m.magnetic_field.y, &m.magnetic_field.z};
  for (auto& v : m.magnetic_field_covariance) f.push_back(&v);
  mutateDoubles(in, f);
  return m;
}

inline void mutate(FuzzedDataProvider& in, sensor_msgs::CameraInfo* m) {
  if (in.ConsumeIntegralInRange<int>(0, 3) != 0) return;  // mostly the good calibration
  mutateHeader(in, &m->header, m->header.frame_id);
  std::vector<double*> f;
  for (auto& v : m->K) f.push_back(&v);
  for (auto& v : m->D) f.push_back(&v);
  for (auto& v : m->P) f.push_back(&v);
  mutateDoubles(in, f);
  switch (in.ConsumeIntegralInRange<int>(0, 9)) {
    case 0: m->D.resize(in.ConsumeIntegralInRange<std::size_t>(0, 14)); break;
    case 1: m->distortion_model = in.ConsumeBool() ? "equidistant" : in.ConsumeRandomLengthString(16); break;
    case 2: m->distortion_model = in.ConsumeBool() ? "rational_polynomial" : "plumb_bob"; break;
    case 3: m->width = in.ConsumeIntegral<std::uint32_t>(); break;
    case 4: m->height = in.ConsumeIntegral<std::uint32_t>(); break;
    case 5: m->binning_x = in.ConsumeIntegralInRange<std::uint32_t>(0, 4); break;
    case 6: m->roi.width = in.ConsumeIntegralInRange<std::uint32_t>(0, 100); break;
    case 7: for (auto& v : m->K) v = 0.0; break;
    default: break;
  }
}

/*! Either the scene's frame, mutated, or a frame of random size, encoding, step and bytes. */
inline void mutate(FuzzedDataProvider& in, sensor_msgs::Image* m) {
  namespace enc = sensor_msgs::image_encodings;
  mutateHeader(in, &m->header, m->header.frame_id);
  static const std::string kEncodings[] = {enc::MONO8, enc::MONO16, enc::RGB8, enc::BGR8, enc::TYPE_32FC1,
                                           enc::BAYER_RGGB8, enc::YUV422, "", enc::RGBA8, enc::MONO16};
  switch (in.ConsumeIntegralInRange<int>(0, 7)) {
    case 0: {  // random geometry and content
      m->encoding = kEncodings[in.ConsumeIntegralInRange<int>(0, 9)];
      m->width = in.ConsumeIntegralInRange<std::uint32_t>(0, 256);  // small: many executions
      m->height = in.ConsumeIntegralInRange<std::uint32_t>(0, 256);
      m->step = in.ConsumeIntegralInRange<std::uint32_t>(0, 4 * m->width + 8);
      m->is_bigendian = in.ConsumeIntegral<std::uint8_t>() & 1;
      const std::size_t want = static_cast<std::size_t>(m->step) * m->height;
      const std::size_t size = in.ConsumeBool() ? want : in.ConsumeIntegralInRange<std::size_t>(0, want + 16);
      const std::vector<std::uint8_t> bytes = in.ConsumeBytes<std::uint8_t>(64);
      m->data.assign(size, 0);
      tile(bytes, &m->data);
      break;
    }
    case 1: m->encoding = kEncodings[in.ConsumeIntegralInRange<int>(0, 9)]; break;
    case 2: m->data.resize(in.ConsumeIntegralInRange<std::size_t>(0, m->data.size())); break;
    case 3: m->step = in.ConsumeIntegralInRange<std::uint32_t>(0, 2 * m->step); break;
    case 4: {  // the scene's size, all saturated, all black or speckled
      const int mode = in.ConsumeIntegralInRange<int>(0, 2);
      std::fill(m->data.begin(), m->data.end(), mode == 0 ? 255 : mode == 1 ? 0 : 10);
      if (mode == 2) {
        for (std::size_t i = 37; i < m->data.size(); i += 97) m->data[i] = 255;
      }
      break;
    }
    case 5: {  // the same bytes as mono16 of either byte order (half the width)
      m->encoding = enc::MONO16;
      m->width /= 2;
      m->is_bigendian = in.ConsumeBool();
      break;
    }
    default: break;
  }
}

inline void mutate(FuzzedDataProvider& in, geometry_msgs::PoseWithCovarianceStamped* m) {
  mutateHeader(in, &m->header, "runway");
  std::vector<double*> f = {&m->pose.pose.position.x,    &m->pose.pose.position.y,    &m->pose.pose.position.z,
                            &m->pose.pose.orientation.x, &m->pose.pose.orientation.y, &m->pose.pose.orientation.z,
                            &m->pose.pose.orientation.w};
  for (auto& v : m->pose.covariance) f.push_back(&v);
  mutateDoubles(in, f);
}

}  // namespace fuzz
}  // namespace beacon_landing
