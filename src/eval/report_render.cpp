// The two renderings of AccuracyReport: a table for people, key=value lines for scripts.
#include <cstdarg>
#include <cstdio>
#include <sstream>

#include "beacon_landing/eval/accuracy_report.hpp"

namespace beacon_landing {
namespace eval {
namespace {

/*! printf into a std::string (the table needs fixed column widths). */
std::string format(const char* pattern, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* pattern, ...) {
  char buffer[512];
  va_list args;
  va_start(args, pattern);
  std::vsnprintf(buffer, sizeof(buffer), pattern, args);
  va_end(args);
  return buffer;
}

std::string percent(const std::optional<double>& fraction) {
  return fraction ? format("%.1f%%", 100.0 * *fraction) : std::string("-");
}

/*! "500" for 500.0, "2.5" for 2.5: band names in keys and in the table. */
std::string bandName(const DistanceBand& band) { return format("%g", band.centre_m); }

std::string bandRow(const BandStats& stats) {
  const std::string label = format("%s +- %g m", bandName(stats.band).c_str(), stats.band.half_width_m);
  const std::string paper =
      format("| %7.2f m %6.1f deg", stats.band.paper_max_position_m, stats.band.paper_max_orientation_deg);
  if (stats.frames == 0) {
    return format("%-14s %6d   %-71s %s\n", label.c_str(), 0, "(no frames in this band)", paper.c_str());
  }
  const std::string bound = stats.bound_frames > 0 ? format("%.3f", stats.rms_position_bound_m) : "-";
  const std::optional<double> ratio = stats.errorToBoundRatio();
  const std::string ratio_text = ratio ? format("%.1f", *ratio) : "-";
  return format("%-14s %6d %8.3f %8.3f %9s %6s %9.3f %9.3f %9.2f %9s %s\n", label.c_str(), stats.frames,
                stats.max_position_error_m, stats.rms_position_error_m, bound.c_str(), ratio_text.c_str(),
                stats.max_horizontal_error_m, stats.max_vertical_error_m, stats.max_abs_yaw_error_deg,
                percent(stats.three_sigma.allAxesFraction()).c_str(), paper.c_str());
}

std::string frameSummary(const AccuracyReport& report) {
  std::string text = format("Frames: %d estimated", report.frames_estimated);
  if (report.has_truth) text += format(", %d scored against truth", report.frames_scored);
  const double tracked = report.frames_estimated > 0
                             ? 100.0 * report.frames_tracked / report.frames_estimated
                             : 0.0;
  text += format(", %d tracked (%.1f%%), %d LOST episode%s\n", report.frames_tracked, tracked,
                 report.lost_episodes, report.lost_episodes == 1 ? "" : "s");
  text += format("Processing time per frame: median %.2f ms, p99 %.2f ms, max %.2f ms\n",
                 report.processing_median_ms, report.processing_p99_ms, report.processing_max_ms);
  return text;
}

const char* convergenceReferenceName(const ConvergenceStats& convergence) {
  return convergence.from_detectable ? "beacons_detectable" : "first_frame";
}

std::string convergenceLine(const ConvergenceStats& convergence) {
  if (convergence.never_detectable) {
    return format("Convergence (error stays below %g m): the beacons never became detectable (%d detected near "
                  "their true projection)\n",
                  kConvergenceThresholdM, kDetectableBeaconsForConvergence);
  }
  if (!convergence.converged) {
    return format("Convergence (error stays below %g m): NOT converged by the last frame\n",
                  kConvergenceThresholdM);
  }
  const std::string from =
      convergence.from_detectable
          ? format("the beacons became detectable (%d detected near their true projection)",
                   kDetectableBeaconsForConvergence)
          : std::string("the first frame");
  return format("Convergence (error stays below %g m): %.2f s after %s (stamp %.3f -> %.3f)\n",
                kConvergenceThresholdM, convergence.time_s, from.c_str(), convergence.reference_stamp,
                convergence.converged_stamp);
}

std::string integrityLine(const IntegrityStats& integrity) {
  const double available =
      integrity.frames_tracked > 0 ? 100.0 * integrity.frames_integrity_ok / integrity.frames_tracked : 0.0;
  return format("Integrity (%d tracked frames): available %.1f%%, missed alarms %d (horizontal %d, vertical %d), "
                "alarms %d of which false %d; median HPL %.2f m, VPL %.2f m\n",
                integrity.frames_tracked, available, integrity.missed_alarms, integrity.missed_alarms_horizontal,
                integrity.missed_alarms_vertical, integrity.alarms, integrity.false_alarms, integrity.median_hpl_m,
                integrity.median_vpl_m);
}

/*! Writes `key=value` lines. */
class KeyValueWriter {
 public:
  KeyValueWriter() { out_.precision(9); }

  template <typename T>
  void add(const std::string& key, const T& value) {
    out_ << key << '=' << value << '\n';
  }
  void addFraction(const std::string& key, const std::optional<double>& fraction) {
    if (fraction) add(key, *fraction);
  }
  void addThreeSigma(const std::string& prefix, const ThreeSigmaStats& stats) {
    add(prefix + ".frames", stats.frames);
    const char* axes[] = {"x", "y", "z"};
    for (int axis = 0; axis < 3; ++axis) addFraction(prefix + "." + axes[axis], stats.axisFraction(axis));
    addFraction(prefix + ".all", stats.allAxesFraction());
  }
  std::string str() const { return out_.str(); }

 private:
  std::ostringstream out_;
};

}  // namespace

std::string renderTable(const AccuracyReport& report) {
  std::string text;
  if (!report.has_truth || report.frames_scored == 0) {
    text += report.has_truth ? "No estimate lies inside the ground truth's time span: accuracy not scored.\n"
                             : "No ground truth: accuracy not scored.\n";
    return text + frameSummary(report);
  }
  text += format("%-14s %6s %8s %8s %9s %6s %9s %9s %9s %9s | %-18s\n", "", "", "", "", "RMS CRLB", "RMS/", "max",
                 "max", "max |yaw|", "3-sigma", "paper Table 1");
  text += format("%-14s %6s %8s %8s %9s %6s %9s %9s %9s %9s | %9s %8s\n", "band (true)", "frames", "max [m]",
                 "RMS [m]", "bound [m]", "bound", "horiz [m]", "vert [m]", "err [deg]", "all axes", "position",
                 "orient.");
  for (const BandStats& band : report.bands) text += bandRow(band);
  text += format("All scored frames: position error max %.3f m, RMS %.3f m\n", report.max_position_error_m,
                 report.rms_position_error_m);
  text += format("Attitude error [deg]: roll max %.3f RMS %.3f, pitch max %.3f RMS %.3f, yaw max %.3f RMS %.3f\n",
                 report.roll.max_abs_deg, report.roll.rms_deg, report.pitch.max_abs_deg,
                 report.pitch.rms_deg, report.yaw.max_abs_deg, report.yaw.rms_deg);
  text += convergenceLine(report.convergence);
  const ThreeSigmaStats& sigma = report.three_sigma;
  text += format("Error within 3 sigma of the published covariance (%d tracked frames): x %s, y %s, z %s, all three %s\n",
                 sigma.frames, percent(sigma.axisFraction(0)).c_str(), percent(sigma.axisFraction(1)).c_str(),
                 percent(sigma.axisFraction(2)).c_str(), percent(sigma.allAxesFraction()).c_str());
  text += integrityLine(report.integrity);
  return text + frameSummary(report);
}

std::string renderKeyValues(const AccuracyReport& report) {
  KeyValueWriter out;
  out.add("truth", report.has_truth ? "yes" : "no");
  out.add("frames.estimated", report.frames_estimated);
  out.add("frames.tracked", report.frames_tracked);
  out.add("frames.scored", report.frames_scored);
  out.add("lost_episodes", report.lost_episodes);
  out.add("stamp.first", report.first_stamp);
  out.add("stamp.last", report.last_stamp);
  out.add("processing_ms.median", report.processing_median_ms);
  out.add("processing_ms.p99", report.processing_p99_ms);
  out.add("processing_ms.max", report.processing_max_ms);
  if (report.frames_scored == 0) return out.str();

  out.add("position.max_m", report.max_position_error_m);
  out.add("position.rms_m", report.rms_position_error_m);
  const std::pair<const char*, const AngleErrorStats*> angles[] = {
      {"roll", &report.roll}, {"pitch", &report.pitch}, {"yaw", &report.yaw}};
  for (const auto& [name, stats] : angles) {
    out.add(std::string(name) + ".max_deg", stats->max_abs_deg);
    out.add(std::string(name) + ".rms_deg", stats->rms_deg);
  }
  out.add("converged", report.convergence.converged ? 1 : 0);
  out.add("convergence.reference", convergenceReferenceName(report.convergence));
  out.add("convergence.reference_stamp", report.convergence.reference_stamp);
  if (report.convergence.converged) {
    out.add("convergence.stamp", report.convergence.converged_stamp);
    out.add("convergence.time_s", report.convergence.time_s);
  }
  out.addThreeSigma("within_3sigma", report.three_sigma);
  out.add("integrity.frames_tracked", report.integrity.frames_tracked);
  out.add("integrity.frames_ok", report.integrity.frames_integrity_ok);
  out.add("integrity.missed_alarms", report.integrity.missed_alarms);
  out.add("integrity.missed_alarms_horizontal", report.integrity.missed_alarms_horizontal);
  out.add("integrity.missed_alarms_vertical", report.integrity.missed_alarms_vertical);
  out.add("integrity.alarms", report.integrity.alarms);
  out.add("integrity.false_alarms", report.integrity.false_alarms);
  out.add("integrity.median_hpl_m", report.integrity.median_hpl_m);
  out.add("integrity.median_vpl_m", report.integrity.median_vpl_m);

  for (const BandStats& band : report.bands) {
    const std::string prefix = "band." + bandName(band.band);
    out.add(prefix + ".half_width_m", band.band.half_width_m);
    out.add(prefix + ".paper_max_position_m", band.band.paper_max_position_m);
    out.add(prefix + ".paper_max_orientation_deg", band.band.paper_max_orientation_deg);
    out.add(prefix + ".frames", band.frames);
    if (band.frames == 0) continue;
    out.add(prefix + ".max_position_m", band.max_position_error_m);
    out.add(prefix + ".rms_position_m", band.rms_position_error_m);
    out.add(prefix + ".max_horizontal_m", band.max_horizontal_error_m);
    out.add(prefix + ".max_vertical_m", band.max_vertical_error_m);
    out.add(prefix + ".max_abs_yaw_deg", band.max_abs_yaw_error_deg);
    out.add(prefix + ".bound_frames", band.bound_frames);
    if (band.bound_frames > 0) {
      out.add(prefix + ".rms_bound_m", band.rms_position_bound_m);
      out.add(prefix + ".rms_position_bound_frames_m", band.rms_position_error_bound_frames_m);
    }
    out.addFraction(prefix + ".rms_to_bound_ratio", band.errorToBoundRatio());
    out.addThreeSigma(prefix + ".within_3sigma", band.three_sigma);
  }
  return out.str();
}

}  // namespace eval
}  // namespace beacon_landing
