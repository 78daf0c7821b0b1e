#include "beacon_landing/ros/estimator_reconfigure.hpp"

namespace beacon_landing {

namespace {

/*! The one list of tunables: calls \p visit(cfg field, core field) for each. */
template <typename Request, typename Core, typename Visit>
void forEachTunable(Request& r, Core& c, Visit visit) {
  visit(r.detector_k_sigma, c.detector.k_sigma);
  visit(r.detector_window_px, c.detector.window_px);
  visit(r.detector_min_contrast, c.detector.min_contrast);
  visit(r.detector_min_support, c.detector.min_support);
  visit(r.detector_max_detections, c.detector.max_detections);
  visit(r.detector_min_separation_px, c.detector.min_separation_px);
  visit(r.detector_significant_bits, c.detector.significant_bits);
  visit(r.filter_robust_p_px, c.filter.robust_p_px);
  visit(r.filter_robust_q, c.filter.robust_q);
  visit(r.filter_acquisition_p_px, c.filter.acquisition_p_px);
  visit(r.filter_likelihood_gain, c.filter.likelihood_gain);
  visit(r.filter_unexplained_light_cost, c.filter.unexplained_light_cost);
  visit(r.filter_resample_ess_ratio, c.filter.resample_ess_ratio);
  visit(r.filter_roughening, c.filter.roughening);
  visit(r.filter_position_noise_m, c.filter.position_noise_m);
  visit(r.filter_yaw_noise_deg, c.filter.yaw_noise_deg);
  visit(r.filter_match_radius_px, c.filter.match_radius_px);
  visit(r.filter_min_matched_beacons, c.filter.min_matched_beacons);
  visit(r.filter_min_matched_ratio, c.filter.min_matched_ratio);
  visit(r.filter_altimeter_sigma_m, c.filter.altimeter_sigma_m);
  visit(r.filter_heading_sigma_deg, c.filter.heading_sigma_deg);
  visit(r.filter_refine, c.filter.refine);
  visit(r.filter_centroid_sigma_px, c.filter.centroid_sigma_px);
  visit(r.integrity_residual_sigma_px, c.integrity.residual_sigma_px);
  visit(r.integrity_min_matched_fraction, c.integrity.min_matched_fraction);
  visit(r.integrity_covariance_inflation, c.integrity.covariance_inflation);
}

}  // namespace

void fromReconfigure(const LandingEstimatorConfig& request, EstimatorConfig* core) {
  forEachTunable(request, *core, [](const auto& from, auto& to) { to = from; });
}

void toReconfigure(const EstimatorConfig& core, LandingEstimatorConfig* request) {
  forEachTunable(*request, core, [](auto& to, const auto& from) { to = from; });
}

EstimatorReconfigure::EstimatorReconfigure(const ros::NodeHandle& private_nh, const EstimatorConfig& running,
                                           Apply apply, Report report)
    : running_(running), apply_(std::move(apply)), report_(std::move(report)) {
  server_ = std::make_unique<dynamic_reconfigure::Server<LandingEstimatorConfig>>(mutex_, private_nh);
  LandingEstimatorConfig initial = LandingEstimatorConfig::__getDefault__();
  toReconfigure(running_, &initial);
  {
    const boost::recursive_mutex::scoped_lock lock(mutex_);
    server_->updateConfig(initial);
  }
  server_->setCallback([this](LandingEstimatorConfig& request, uint32_t level) { onRequest(request, level); });
}

void EstimatorReconfigure::onRequest(LandingEstimatorConfig& request, uint32_t /*level*/) {
  if (!seeded_) {  // setCallback's first call hands back the running values just seeded
    seeded_ = true;
    return;
  }
  EstimatorConfig requested = running_;
  fromReconfigure(request, &requested);
  std::string error;
  if (apply_(requested, &error)) {
    running_ = requested;
    report_("");
    return;
  }
  toReconfigure(running_, &request);  // the answer and the published state keep the running values
  report_(error);
}

}  // namespace beacon_landing
