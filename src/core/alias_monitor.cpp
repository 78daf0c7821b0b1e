#include "beacon_landing/core/alias_monitor.hpp"

#include <algorithm>
#include <cmath>

namespace beacon_landing {

namespace {
// Fewer coinciding beacons than this are no pattern a filter could lock on.
constexpr int kMinOverlapBeacons = 3;

struct CandidateShift {
  Eigen::Vector2d shift;
  int overlap;
};

/*! Beacons that \p shift moves within \p tolerance_m of another beacon; \p mean_offset gets the
 *  mean of those pairs' exact offsets. */
int overlapUnder(const std::vector<Eigen::Vector2d>& beacons, const Eigen::Vector2d& shift, double tolerance_m,
                 Eigen::Vector2d* mean_offset) {
  int count = 0;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& from : beacons) {
    for (const Eigen::Vector2d& to : beacons) {
      if ((from + shift - to).norm() <= tolerance_m) {
        ++count;
        sum += to - from;
        break;
      }
    }
  }
  *mean_offset = count > 0 ? Eigen::Vector2d(sum / count) : shift;
  return count;
}
}  // namespace

std::vector<Eigen::Vector2d> findLayoutAliases(const std::vector<Eigen::Vector2d>& beacons, double tolerance_m,
                                               double min_overlap_fraction, int max_aliases) {
  const int min_overlap = std::max(
      kMinOverlapBeacons, static_cast<int>(std::ceil(min_overlap_fraction * static_cast<double>(beacons.size()))));
  std::vector<CandidateShift> candidates;
  for (size_t i = 0; i < beacons.size(); ++i) {
    for (size_t j = 0; j < beacons.size(); ++j) {
      const Eigen::Vector2d shift = beacons[j] - beacons[i];
      if (i == j || shift.norm() <= 2.0 * tolerance_m) continue;
      const bool known = std::any_of(candidates.begin(), candidates.end(), [&](const CandidateShift& c) {
        return (c.shift - shift).norm() <= tolerance_m;
      });
      if (known) continue;
      Eigen::Vector2d mean_offset;
      const int overlap = overlapUnder(beacons, shift, tolerance_m, &mean_offset);
      if (overlap >= min_overlap) candidates.push_back({mean_offset, overlap});
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const CandidateShift& a, const CandidateShift& b) {
    if (a.overlap != b.overlap) return a.overlap > b.overlap;
    return a.shift.norm() < b.shift.norm();
  });
  std::vector<Eigen::Vector2d> aliases;
  for (const CandidateShift& c : candidates) {
    if (static_cast<int>(aliases.size()) >= max_aliases) break;
    aliases.push_back(c.shift);
  }
  return aliases;
}

namespace {
/*! log Gamma(x) for x > 0, by lgamma_r: std::lgamma writes the global signgam, and several
 *  estimators may run in one nodelet manager's threads. */
double logGamma(double x) {
  int sign;
  return lgamma_r(x, &sign);
}
/*! log B(a, b). */
double logBeta(double a, double b) { return logGamma(a) + logGamma(b) - logGamma(a + b); }
}  // namespace

void AliasMonitor::configure(const AliasConfig& config, const std::vector<Eigen::Vector2d>& beacons) {
  config_ = config;
  dead_prior_ = config.dead_beacon_probability * config.dead_beacon_prior_weight;
  lit_prior_ = (1.0 - config.dead_beacon_probability) * config.dead_beacon_prior_weight;
  log_false_light_ = std::log(config.false_light_probability);
  log_no_false_light_ = std::log1p(-config.false_light_probability);
  aliases_.clear();
  if (config.enabled)
    aliases_ = findLayoutAliases(beacons, config.overlap_tolerance_m, config.min_overlap_fraction, config.max_aliases);

  // A pose shifted by d sees beacon b where the estimate sees the ground point b - d.
  ground_points_.clear();
  std::vector<std::vector<size_t>> members(aliases_.size() + 1);
  for (size_t h = 0; h <= aliases_.size(); ++h) {
    const Eigen::Vector2d shift = h == 0 ? Eigen::Vector2d::Zero() : aliases_[h - 1];
    for (const Eigen::Vector2d& b : beacons) {
      const Eigen::Vector2d point = b - shift;
      size_t g = 0;
      while (g < ground_points_.size() && (ground_points_[g] - point).norm() > config.overlap_tolerance_m) ++g;
      if (g == ground_points_.size()) ground_points_.push_back(point);
      members[h].push_back(g);
    }
  }
  has_beacon_.assign(aliases_.size() + 1, std::vector<bool>(ground_points_.size(), false));
  for (size_t h = 0; h < members.size(); ++h)
    for (size_t g : members[h]) has_beacon_[h][g] = true;
  projection_.setBeacons(ground_points_);
  projected_.resize(ground_points_.size());
  in_view_.resize(ground_points_.size());
  depth_.resize(ground_points_.size());
  evidence_.assign(aliases_.size(), 0.0);
  weight_.assign(aliases_.size(), 0.0);
  reset();
}

void AliasMonitor::reset() {
  looks_.assign(ground_points_.size(), 0);
  lit_looks_.assign(ground_points_.size(), 0);
  std::fill(evidence_.begin(), evidence_.end(), 0.0);
}

double AliasMonitor::cost(size_t h) const {
  // The points counted so far: those where the pose puts a beacon (how many of them dark), and
  // those where it puts none (how many of them lit).
  int beacons = 0, dark = 0, empty = 0, false_lights = 0;
  for (size_t g = 0; g < ground_points_.size(); ++g) {
    if (looks_[g] < config_.min_looks) continue;
    const bool lit = 2 * lit_looks_[g] >= looks_[g];
    if (has_beacon_[h][g]) {
      ++beacons;
      dark += !lit;
    } else {
      ++empty;
      false_lights += lit;
    }
  }
  // The rate of dark beacons is integrated out under its Beta prior (beta-binomial): a pose
  // with 5 of its 16 beacons dark makes a high rate likely, and two more dark ones then cost a
  // factor of about 300 (test_alias_monitor.cpp), not the 10^4 of a rate fixed at 0.01.
  const double dead_beacons =
      logBeta(dead_prior_ + dark, lit_prior_ + beacons - dark) - logBeta(dead_prior_, lit_prior_);
  const double steady_lights = false_lights * log_false_light_ + (empty - false_lights) * log_no_false_light_;
  return -(dead_beacons + steady_lights);
}

AliasAssessment AliasMonitor::update(const Eigen::Vector3d& position, double yaw, double roll, double pitch,
                                     const Eigen::Vector2d& attitude_offset, const CameraModel& camera,
                                     const Eigen::Isometry3d& base_to_camera, const NearestLightField& field,
                                     double match_radius_px, double integrity_risk) {
  AliasAssessment assessment;
  if (aliases_.empty()) return assessment;
  projection_.prepare(camera, base_to_camera, roll, pitch);
  projection_.project(position, yaw, attitude_offset, &projected_, &in_view_, &depth_);
  // A point is looked at when in view and resolved from every point in front of it: a light
  // near two points far down the rows belongs to the nearer (the brighter) one.
  for (size_t g = 0; g < ground_points_.size(); ++g) {
    if (!in_view_[g]) continue;
    bool resolved = true;
    for (size_t f = 0; f < ground_points_.size() && resolved; ++f)
      resolved = f == g || !in_view_[f] || depth_[f] >= depth_[g] ||
                 (projected_[f] - projected_[g]).norm() > config_.resolution_px;
    if (!resolved) continue;
    ++looks_[g];
    if (field.distance(projected_[g].x(), projected_[g].y()) <= match_radius_px) ++lit_looks_[g];
  }

  const double own = cost(0);
  double strongest = 0.0;  // the estimate's own log-likelihood ratio against itself
  for (size_t k = 0; k < aliases_.size(); ++k) {
    evidence_[k] = own - cost(k + 1);
    strongest = std::max(strongest, evidence_[k]);
  }
  // Posterior weights under equal priors, relative to the strongest for range.
  double total = std::exp(-strongest);
  for (double e : evidence_) total += std::exp(e - strongest);
  for (size_t k = 0; k < aliases_.size(); ++k) {
    weight_[k] = std::exp(evidence_[k] - strongest) / total;
    assessment.probability += weight_[k];
  }
  // The heaviest aliases are covered until the mass left out is at most the integrity risk: six
  // aliases of 2e-4 each are ruled out no more than one of 1.2e-3.
  double left_out = assessment.probability;
  for (size_t covered = 0; covered < aliases_.size() && left_out > integrity_risk; ++covered) {
    const size_t k = static_cast<size_t>(std::max_element(weight_.begin(), weight_.end()) - weight_.begin());
    assessment.not_ruled_out = true;
    assessment.spread += aliases_[k] * aliases_[k].transpose();
    left_out -= weight_[k];
    weight_[k] = -1.0;  // covered
  }
  return assessment;
}

}  // namespace beacon_landing
