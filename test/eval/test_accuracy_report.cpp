// Known errors in, the known table out.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <sstream>
#include <stdexcept>

#include "beacon_landing/eval/accuracy_report.hpp"
#include "beacon_landing/eval/frame_csv.hpp"
#include "scorer_fixtures.hpp"

namespace beacon_landing {
namespace eval {
namespace {

using fixtures::estimateAt;
using fixtures::truthAt;

constexpr double kStart = 100.0;
const EstimatorState kInit = EstimatorState::kInitializing;
const EstimatorState kTrack = EstimatorState::kTracking;
const EstimatorState kLost = EstimatorState::kLost;

/*! One frame of the synthetic approach: the truth is at horizontal distance \p distance from the
 *  landing point, the estimate off by exactly \p offset (m) and \p attitude_offset_deg. */
struct PlannedFrame {
  PlannedFrame(double distance, const Eigen::Vector3d& offset, EstimatorState state,
               const Eigen::Vector3d& attitude_offset_deg = Eigen::Vector3d::Zero(),
               std::optional<double> bound = std::nullopt)
      : distance(distance), offset(offset), state(state), attitude_offset_deg(attitude_offset_deg),
        bound(bound) {}
  double distance;
  Eigen::Vector3d offset;
  EstimatorState state;
  Eigen::Vector3d attitude_offset_deg;
  std::optional<double> bound;
};

// One frame per second from kStart; comments say which band the frame falls in.
const std::vector<PlannedFrame> kApproach = {
    {800, {20, 0, 0}, kInit},                        // t0: prior, far off
    {700, {0, 6, 0}, kTrack},                        // t1: last frame not below 5 m
    {600, {3, 0, 0}, kTrack},                        // t2: converged from here
    {550, {0, 0, 2}, kTrack, {0, 0, 1.0}},           // t3: 500 band, upper edge
    {500, {1.8, 2.4, 0}, kTrack, {0.3, 0, -2.0}},    // t4: 500 band
    {449, {4, 0, 0}, kTrack},                        // t5: just below the 500 band
    {450, {0, 0, 1}, kTrack},                        // t6: 500 band, lower edge
    {111, {0, 0, 0.3}, kLost},                       // t7: just above the 100 band
    {110, {0.6, 0, 0.8}, kTrack, {0, -0.4, 0.5}, 0.3},  // t8: 100 band, upper edge
    {100, {0, 0.5, 0}, kLost, {0, 0, 0}, 0.4},       // t9: 100 band (truth off the centreline)
    {90, {0, 0, -0.2}, kTrack},                      // t10: 100 band, lower edge
    {89.9, {0.1, 0, 0}, kTrack},                     // t11: just below the 100 band
    {15, {0.03, 0.04, 0}, kTrack},                   // t12: 10 band, upper edge
    {10, {0, 0, 0.1}, kLost, {0, 0, -0.08}},         // t13: 10 band
    {5, {0.06, 0, 0.08}, kTrack},                    // t14: 10 band, lower edge
    {4.9, {0, 0, 0}, kTrack},                        // t15: below the 10 band
};

const Eigen::Vector3d kTrueAttitude(0.02, -0.05, 0.1);

Eigen::Vector3d truePosition(double distance, size_t index) {
  // Frame t9 is off the centreline to check that the distance is horizontal, not along x.
  if (index == 9) return Eigen::Vector3d(-0.6 * distance, 0.8 * distance, 5.0);
  return Eigen::Vector3d(-distance, 0.0, 0.05 * distance);
}

struct PlannedRun {
  std::vector<EstimateSample> estimates;
  TruthTrajectory truth;
};

PlannedRun plannedRun() {
  PlannedRun run;
  std::vector<TruthSample> truth;
  for (size_t i = 0; i < kApproach.size(); ++i) {
    const PlannedFrame& frame = kApproach[i];
    const double stamp = kStart + static_cast<double>(i);
    const Eigen::Vector3d position = truePosition(frame.distance, i);
    truth.push_back(truthAt(stamp, position, kTrueAttitude));
    const Eigen::Vector3d attitude = kTrueAttitude + frame.attitude_offset_deg * kPi / 180.0;
    EstimateSample estimate = estimateAt(stamp, position + frame.offset, attitude, frame.state, 1.0);
    estimate.result.processing_time_ms = static_cast<double>(i + 1);
    estimate.position_bound_m = frame.bound;
    run.estimates.push_back(estimate);
  }
  run.truth = TruthTrajectory(truth);
  return run;
}

std::map<std::string, std::string> parseKeyValues(const std::string& text) {
  std::map<std::string, std::string> values;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    const size_t equals = line.find('=');
    EXPECT_NE(equals, std::string::npos) << line;
    EXPECT_EQ(line.find(' '), std::string::npos) << line;
    values[line.substr(0, equals)] = line.substr(equals + 1);
  }
  return values;
}

const BandStats& band(const AccuracyReport& report, double centre) {
  for (const BandStats& stats : report.bands) {
    if (stats.band.centre_m == centre) return stats;
  }
  throw std::runtime_error("no band");
}

TEST(DistanceBands, ArePaperTable1WithTenPercentOrFiveMetres) {
  const std::vector<DistanceBand>& bands = paperBands();
  ASSERT_EQ(bands.size(), 3u);
  EXPECT_DOUBLE_EQ(bands[0].half_width_m, 50.0);
  EXPECT_DOUBLE_EQ(bands[1].half_width_m, 10.0);
  EXPECT_DOUBLE_EQ(bands[2].half_width_m, 5.0);
  EXPECT_DOUBLE_EQ(bands[0].paper_max_position_m, 4.12);
  EXPECT_DOUBLE_EQ(bands[1].paper_max_orientation_deg, 1.5);
  EXPECT_DOUBLE_EQ(bands[2].paper_max_position_m, 0.15);
  EXPECT_TRUE(bands[2].contains(5.0));
  EXPECT_TRUE(bands[2].contains(15.0));
  EXPECT_FALSE(bands[2].contains(4.999));
  EXPECT_FALSE(bands[2].contains(15.001));
}

TEST(AccuracyReport, KnownErrorsGiveTheKnownBands) {
  const PlannedRun run = plannedRun();
  const AccuracyReport report = computeAccuracyReport(run.estimates, run.truth);
  ASSERT_TRUE(report.has_truth);
  EXPECT_EQ(report.frames_estimated, 16);
  EXPECT_EQ(report.frames_scored, 16);

  const BandStats& far = band(report, 500);
  EXPECT_EQ(far.frames, 3);  // t3, t4, t6
  EXPECT_NEAR(far.max_position_error_m, 3.0, 1e-9);
  EXPECT_NEAR(far.rms_position_error_m, std::sqrt((4.0 + 9.0 + 1.0) / 3.0), 1e-9);
  EXPECT_NEAR(far.max_horizontal_error_m, 3.0, 1e-9);
  EXPECT_NEAR(far.max_vertical_error_m, 2.0, 1e-9);
  EXPECT_NEAR(far.max_abs_yaw_error_deg, 2.0, 1e-9);
  EXPECT_EQ(far.bound_frames, 0);

  const BandStats& near = band(report, 100);
  EXPECT_EQ(near.frames, 3);  // t8, t9, t10
  EXPECT_NEAR(near.max_position_error_m, 1.0, 1e-9);
  EXPECT_NEAR(near.rms_position_error_m, std::sqrt((1.0 + 0.25 + 0.04) / 3.0), 1e-9);
  EXPECT_NEAR(near.max_horizontal_error_m, 0.6, 1e-9);
  EXPECT_NEAR(near.max_vertical_error_m, 0.8, 1e-9);
  EXPECT_NEAR(near.max_abs_yaw_error_deg, 0.5, 1e-9);
  EXPECT_EQ(near.bound_frames, 2);
  EXPECT_NEAR(near.rms_position_bound_m, std::sqrt((0.09 + 0.16) / 2.0), 1e-12);
  EXPECT_EQ(near.three_sigma.frames, 2);  // t9 is LOST

  const BandStats& touchdown = band(report, 10);
  EXPECT_EQ(touchdown.frames, 3);  // t12, t13, t14
  EXPECT_NEAR(touchdown.max_position_error_m, 0.1, 1e-9);
  EXPECT_NEAR(touchdown.rms_position_error_m, std::sqrt((0.0025 + 0.01 + 0.01) / 3.0), 1e-9);
  EXPECT_NEAR(touchdown.max_abs_yaw_error_deg, 0.08, 1e-9);
}

TEST(AccuracyReport, OverallAttitudeConvergenceTrackingAndTiming) {
  const PlannedRun run = plannedRun();
  const AccuracyReport report = computeAccuracyReport(run.estimates, run.truth);
  EXPECT_NEAR(report.max_position_error_m, 20.0, 1e-9);
  EXPECT_NEAR(report.roll.max_abs_deg, 0.3, 1e-9);
  EXPECT_NEAR(report.roll.rms_deg, std::sqrt(0.09 / 16.0), 1e-9);
  EXPECT_NEAR(report.pitch.max_abs_deg, 0.4, 1e-9);
  EXPECT_NEAR(report.yaw.max_abs_deg, 2.0, 1e-9);

  EXPECT_TRUE(report.convergence.converged);
  EXPECT_DOUBLE_EQ(report.convergence.reference_stamp, kStart);
  EXPECT_DOUBLE_EQ(report.convergence.converged_stamp, kStart + 2.0);
  EXPECT_DOUBLE_EQ(report.convergence.time_s, 2.0);

  EXPECT_EQ(report.frames_tracked, 12);
  EXPECT_EQ(report.lost_episodes, 3);  // t7, t9, t13

  EXPECT_DOUBLE_EQ(report.processing_median_ms, 8.5);   // of 1..16
  EXPECT_DOUBLE_EQ(report.processing_p99_ms, 15.85);
  EXPECT_DOUBLE_EQ(report.processing_max_ms, 16.0);
}

TEST(AccuracyReport, ThreeSigmaCountsTrackedFramesPerAxis) {
  const PlannedRun run = plannedRun();
  const ThreeSigmaStats sigma = computeAccuracyReport(run.estimates, run.truth).three_sigma;
  // Sigma is 1 m: t1 is 6 m off in y, t5 4 m off in x; t2's 3 m in x is exactly on the edge.
  EXPECT_EQ(sigma.frames, 12);
  EXPECT_EQ(sigma.within_axis[0], 11);
  EXPECT_EQ(sigma.within_axis[1], 11);
  EXPECT_EQ(sigma.within_axis[2], 12);
  EXPECT_EQ(sigma.within_all_axes, 10);
  EXPECT_DOUBLE_EQ(*sigma.allAxesFraction(), 10.0 / 12.0);
  EXPECT_FALSE(ThreeSigmaStats().allAxesFraction());
}

TEST(AccuracyReport, NotConvergedWhenTheLastFrameIsFarOff) {
  const TruthTrajectory truth({truthAt(0.0, {-500, 0, 25}), truthAt(1.0, {-475, 0, 24})});
  const AccuracyReport report =
      computeAccuracyReport({estimateAt(0.0, {-500, 1, 25}), estimateAt(1.0, {-475, 6, 24})}, truth);
  EXPECT_FALSE(report.convergence.converged);
  const std::map<std::string, std::string> values = parseKeyValues(renderKeyValues(report));
  EXPECT_EQ(values.at("converged"), "0");
  EXPECT_EQ(values.count("convergence.time_s"), 0u);
  EXPECT_NE(renderTable(report).find("NOT converged"), std::string::npos);
}

TEST(AccuracyReport, ConvergenceIsTimedFromTheBeaconsBecomingDetectable) {
  // Four frames 1 s apart; the error is 20 m until t2 and 1 m from then on; the beacons are
  // detectable (4 near their true projection) from t1.
  std::vector<TruthSample> samples;
  std::vector<EstimateSample> estimates;
  const int detected[] = {0, 3, 4, 9};  // t1 has too few
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d truth_position(-500.0 + 25.0 * i, 0.0, 25.0);
    samples.push_back(truthAt(i, truth_position));
    EstimateSample e = estimateAt(i, truth_position + Eigen::Vector3d(i < 2 ? 20.0 : 1.0, 0.0, 0.0));
    e.detected_beacons = detected[i];
    estimates.push_back(e);
  }
  const TruthTrajectory truth(samples);
  AccuracyReport report = computeAccuracyReport(estimates, truth);
  EXPECT_TRUE(report.convergence.from_detectable);
  EXPECT_TRUE(report.convergence.converged);
  EXPECT_DOUBLE_EQ(report.convergence.reference_stamp, 2.0);
  EXPECT_DOUBLE_EQ(report.convergence.time_s, 0.0);
  EXPECT_EQ(parseKeyValues(renderKeyValues(report)).at("convergence.reference"), "beacons_detectable");
  EXPECT_NE(renderTable(report).find("became detectable"), std::string::npos);

  estimates[2].detected_beacons = 2;  // detectable from t3 only: converged before, time 0
  estimates[1].detected_beacons = 5;  // ... unless t1 counts: then 1 s
  report = computeAccuracyReport(estimates, truth);
  EXPECT_DOUBLE_EQ(report.convergence.reference_stamp, 1.0);
  EXPECT_DOUBLE_EQ(report.convergence.time_s, 1.0);

  for (EstimateSample& e : estimates) e.detected_beacons = 1;  // never detectable
  report = computeAccuracyReport(estimates, truth);
  EXPECT_TRUE(report.convergence.never_detectable);
  EXPECT_FALSE(report.convergence.converged);
  EXPECT_NE(renderTable(report).find("never became detectable"), std::string::npos);
}

TEST(AccuracyReport, NonFiniteEstimateCountsAsInfinitelyWrong) {
  const TruthTrajectory truth({truthAt(0.0, {-500, 0, 25})});
  EstimateSample broken = estimateAt(0.0, {-500, 0, 25});
  broken.result.pose.position.x() = std::nan("");
  const AccuracyReport report = computeAccuracyReport({broken}, truth);
  EXPECT_TRUE(std::isinf(band(report, 500).max_position_error_m));
  EXPECT_FALSE(report.convergence.converged);
  EXPECT_EQ(report.three_sigma.within_axis[0], 0);
}

TEST(LostEpisodes, CountTransitionsIntoLost) {
  const std::vector<EstimatorState> states = {kInit, kLost, kTrack, kLost, kLost, kTrack, kLost};
  std::vector<EstimateSample> estimates;
  for (size_t i = 0; i < states.size(); ++i) {
    estimates.push_back(estimateAt(static_cast<double>(i), {0, 0, 0}, {0, 0, 0}, states[i]));
  }
  EXPECT_EQ(computeAccuracyReport(estimates, TruthTrajectory()).lost_episodes, 3);
  // A run that starts LOST has had one episode already; the order of the input does not matter.
  std::reverse(estimates.begin(), estimates.begin() + 3);
  estimates[2].result.state = kLost;
  EXPECT_EQ(computeAccuracyReport(estimates, TruthTrajectory()).lost_episodes, 3);
}

TEST(AccuracyReport, EmptyBandsAreReportedAsEmpty) {
  // Only far frames: the 100 m and 10 m bands stay empty.
  const TruthTrajectory truth({truthAt(0.0, {-500, 0, 25}), truthAt(1.0, {-480, 0, 24})});
  const AccuracyReport report =
      computeAccuracyReport({estimateAt(0.0, {-499, 0, 25}), estimateAt(1.0, {-480, 0, 24.5})}, truth);
  EXPECT_EQ(band(report, 500).frames, 2);
  EXPECT_EQ(band(report, 100).frames, 0);
  EXPECT_EQ(band(report, 10).frames, 0);

  const std::string key_values = renderKeyValues(report);
  const std::map<std::string, std::string> values = parseKeyValues(key_values);
  EXPECT_EQ(values.at("band.100.frames"), "0");
  EXPECT_EQ(values.count("band.100.max_position_m"), 0u);
  EXPECT_EQ(values.at("band.500.frames"), "2");
  EXPECT_DOUBLE_EQ(std::stod(values.at("band.500.max_position_m")), 1.0);
  const std::string table = renderTable(report);
  EXPECT_NE(table.find("(no frames in this band)"), std::string::npos);
  for (const std::string& text : {key_values, table}) {
    EXPECT_EQ(text.find("nan"), std::string::npos) << text;
  }
}

TEST(AccuracyReport, RendersTheKnownNumbers) {
  const PlannedRun run = plannedRun();
  const AccuracyReport report = computeAccuracyReport(run.estimates, run.truth);
  const std::map<std::string, std::string> values = parseKeyValues(renderKeyValues(report));
  EXPECT_EQ(values.at("truth"), "yes");
  EXPECT_EQ(values.at("frames.tracked"), "12");
  EXPECT_EQ(values.at("lost_episodes"), "3");
  EXPECT_EQ(values.at("converged"), "1");
  EXPECT_EQ(values.at("convergence.reference"), "first_frame");
  EXPECT_DOUBLE_EQ(std::stod(values.at("convergence.time_s")), 2.0);
  EXPECT_DOUBLE_EQ(std::stod(values.at("band.500.max_position_m")), 3.0);
  EXPECT_DOUBLE_EQ(std::stod(values.at("band.100.max_abs_yaw_deg")), 0.5);
  EXPECT_NEAR(std::stod(values.at("band.100.rms_bound_m")), std::sqrt(0.125), 1e-8);
  EXPECT_EQ(values.count("band.500.rms_bound_m"), 0u);
  // The ratio compares the error and the bound over the same frames (those with a bound).
  const BandStats& hundred = band(report, 100);
  ASSERT_TRUE(hundred.errorToBoundRatio());
  EXPECT_NEAR(*hundred.errorToBoundRatio(), hundred.rms_position_error_bound_frames_m / std::sqrt(0.125), 1e-12);
  EXPECT_NEAR(std::stod(values.at("band.100.rms_to_bound_ratio")), *hundred.errorToBoundRatio(), 1e-8);
  EXPECT_EQ(values.count("band.500.rms_to_bound_ratio"), 0u);
  EXPECT_FALSE(band(report, 500).errorToBoundRatio());
  EXPECT_NEAR(std::stod(values.at("within_3sigma.all")), 10.0 / 12.0, 1e-8);
  EXPECT_DOUBLE_EQ(std::stod(values.at("band.10.paper_max_position_m")), 0.15);

  const std::string table = renderTable(report);
  EXPECT_NE(table.find("500 +- 50 m"), std::string::npos) << table;
  EXPECT_NE(table.find("4.12 m"), std::string::npos) << table;
  EXPECT_NE(table.find("2.00 s after the first frame"), std::string::npos) << table;
  EXPECT_NE(table.find("3 LOST episodes"), std::string::npos) << table;
}

TEST(AccuracyReport, WithoutTruthReportsOnlyTheEstimates) {
  const AccuracyReport report =
      computeAccuracyReport({estimateAt(5.0, {0, 0, 0}), estimateAt(6.0, {0, 0, 0})}, TruthTrajectory());
  EXPECT_FALSE(report.has_truth);
  EXPECT_EQ(report.frames_estimated, 2);
  EXPECT_EQ(report.frames_scored, 0);
  const std::map<std::string, std::string> values = parseKeyValues(renderKeyValues(report));
  EXPECT_EQ(values.at("truth"), "no");
  EXPECT_EQ(values.count("band.500.frames"), 0u);
  EXPECT_NE(renderTable(report).find("No ground truth"), std::string::npos);
  // Nothing at all must not crash either.
  EXPECT_NE(renderTable(computeAccuracyReport({}, TruthTrajectory())).find("0 estimated"), std::string::npos);
}

TEST(FrameCsv, OneRowPerEstimateWithEmptyTruthCellsOutsideTheSpan) {
  const PlannedRun run = plannedRun();
  std::vector<EstimateSample> estimates = run.estimates;
  estimates.push_back(estimateAt(kStart + 100.0, {1, 2, 3}));  // after the truth ends
  std::ostringstream csv;
  writeFrameCsv(csv, estimates, run.truth);

  std::istringstream lines(csv.str());
  std::string header;
  std::getline(lines, header);
  const long columns = std::count(header.begin(), header.end(), ',') + 1;
  EXPECT_EQ(columns, 44);
  std::vector<std::string> rows;
  for (std::string row; std::getline(lines, row);) {
    EXPECT_EQ(std::count(row.begin(), row.end(), ',') + 1, columns) << row;
    rows.push_back(row);
  }
  ASSERT_EQ(rows.size(), estimates.size());
  const std::string first_row_start = std::string("100.000000,") + toString(kInit) + ",-780,0,40,";
  EXPECT_EQ(rows[0].rfind(first_row_start, 0), 0u) << rows[0];
  EXPECT_NE(rows[0].find(",-800,0,40,"), std::string::npos) << rows[0];   // truth
  EXPECT_NE(rows[0].find(",800,20,0,0,20,"), std::string::npos) << rows[0];  // distance, errors
  EXPECT_NE(rows.back().find(",,,,,,,,,,,,,,"), std::string::npos) << rows.back();
}

}  // namespace
}  // namespace eval
}  // namespace beacon_landing
