#include "beacon_landing/ros/input_diagnostics.hpp"

namespace beacon_landing {

namespace {

// FrequencyStatus's defaults: 10 % tolerance on the range, rate over the last 5 updates.
constexpr double kRateTolerance = 0.1;
constexpr int kRateWindow = 5;

}  // namespace

InputDiagnostics::InputDiagnostics(diagnostic_updater::Updater* updater, const DiagnosticsOptions& options)
    : options_(options) {
  const diagnostic_updater::TimeStampStatusParam delays(options_.min_stamp_delay_s, options_.max_stamp_delay_s);
  const struct {
    const char* name;
    RateRange* range;
  } inputs[kInputCount] = {{"camera", &options_.camera},
                           {"imu", &options_.imu},
                           {"altimeter", &options_.altimeter},
                           {"magnetometer", &options_.magnetometer}};
  for (int i = 0; i < kInputCount; ++i) {
    topics_[i] = std::make_unique<diagnostic_updater::TopicDiagnostic>(
        inputs[i].name, *updater,
        diagnostic_updater::FrequencyStatusParam(&inputs[i].range->min_hz, &inputs[i].range->max_hz,
                                                 kRateTolerance, kRateWindow),
        delays);
  }
}

void InputDiagnostics::tick(Input input, const ros::Time& stamp) { topics_[static_cast<int>(input)]->tick(stamp); }

}  // namespace beacon_landing
