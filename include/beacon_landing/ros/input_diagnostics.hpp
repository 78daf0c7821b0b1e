#pragma once
/*! \file input_diagnostics.hpp
 *  One diagnostic_updater TopicDiagnostic per sensor input (camera, IMU, altimeter,
 *  magnetometer): the rate against its expected range (FrequencyStatus) and the delay of the
 *  header stamps behind ros::Time::now() (TimeStampStatus). Ranges from DiagnosticsOptions.
 */

#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/publisher.h>
#include <ros/time.h>

#include <memory>

#include "beacon_landing/params/pipeline_options.hpp"

namespace beacon_landing {

class InputDiagnostics {
 public:
  enum class Input { kCamera = 0, kImu = 1, kAltimeter = 2, kMagnetometer = 3 };

  /*! Adds the four tasks to \p updater, which must outlive this object. */
  InputDiagnostics(diagnostic_updater::Updater* updater, const DiagnosticsOptions& options);

  /*! A message of \p input arrived, stamped \p stamp. */
  void tick(Input input, const ros::Time& stamp);

 private:
  static constexpr int kInputCount = 4;
  DiagnosticsOptions options_;  // FrequencyStatusParam keeps pointers to these ranges
  std::unique_ptr<diagnostic_updater::TopicDiagnostic> topics_[kInputCount];
};

}  // namespace beacon_landing
