#include "beacon_landing/core/landing_estimator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "beacon_landing/core/alias_monitor.hpp"
#include "beacon_landing/core/alias_probe_gate.hpp"
#include "beacon_landing/core/altimeter_watch.hpp"
#include "beacon_landing/core/beacon_likelihood.hpp"
#include "beacon_landing/core/geometry.hpp"
#include "beacon_landing/core/imu_buffer.hpp"
#include "beacon_landing/core/motion_model.hpp"
#include "beacon_landing/core/nearest_light_field.hpp"
#include "beacon_landing/core/particle_set.hpp"
#include "beacon_landing/core/pose_hypotheses.hpp"
#include "beacon_landing/core/pose_refiner.hpp"
#include "beacon_landing/core/prior_track.hpp"
#include "beacon_landing/core/position_smoother.hpp"
#include "beacon_landing/core/sensor_likelihoods.hpp"

namespace beacon_landing {

const char* toString(EstimatorState state) {
  switch (state) {
    case EstimatorState::kInitializing: return "INITIALIZING";
    case EstimatorState::kTracking: return "TRACKING";
    case EstimatorState::kLost: return "LOST";
  }
  return "UNKNOWN";
}

const char* toString(InputVerdict verdict) {
  switch (verdict) {
    case InputVerdict::kAccepted: return "accepted";
    case InputVerdict::kNoCamera: return "no camera model yet";
    case InputVerdict::kNoImu: return "no IMU attitude at the image stamp";
    case InputVerdict::kBadImage: return "image size or depth does not match the camera";
    case InputVerdict::kStale: return "stamp not newer than the previous one";
  }
  return "unknown";
}

namespace {
// While lost, the random walks widen by this factor so the cloud keeps covering the truth.
constexpr double kLostNoiseScale = 2.0;
// Floors of a re-seed's spread: even a confident cloud that lost lock is re-seeded this wide.
constexpr double kReseedMinSigmaXyM = 5.0;
constexpr double kReseedMinSigmaZM = 2.0;
constexpr double kReseedMinSigmaYawRad = degToRad(1.0);
// Spread of the particles placed on a two-light hypothesis: its pixel noise at a few hundred
// metres, so that the likelihood, not the draw, picks the exact pose.
constexpr double kHypothesisSigmaXyM = 1.0;
// Strongest lights paired for hypotheses, and hypotheses kept: 12 lights give 66 pairs.
constexpr int kHypothesisLights = 12;
constexpr int kHypothesisCount = 24;
// Hypotheses are cast at the cloud's pitch and this many filter/attitude_sigma_deg either side
// (proposeFromLights()).
constexpr int kHypothesisPitchSigmas = 2;
constexpr double kHypothesisSigmaZM = 0.3;
constexpr double kHypothesisSigmaYawRad = degToRad(0.2);
}  // namespace

class LandingEstimator::Impl {
 public:
  explicit Impl(const EstimatorConfig& config)
      : config_(config),
        detector_(config.detector),
        motion_(config.filter),
        altimeter_(config.filter),
        heading_(config.filter, config.runway.azimuth_rad, config.magnetic_declination_rad),
        integrity_(config.integrity),
        smoother_(smootherOptions(config.filter)) {
    beacons_.setBeacons(config.runway.beacons);
    alias_monitor_.configure(config.alias, config.runway.beacons);
    particles_.resize(config.filter.particle_count);
    reserveForLights();
    pitch_hypotheses_.reserve(kHypothesisCount);
    hypothesis_list_.reserve((2 * kHypothesisPitchSigmas + 1) * kHypothesisCount);
    reset();
  }

  void reset() {
    rng_.reseed(config_.random_seed != 0 ? config_.random_seed
                                         : static_cast<std::uint64_t>(
                                               std::chrono::steady_clock::now().time_since_epoch().count()));
    imu_.clear();
    has_range_ = has_magnetic_ = false;
    last_frame_stamp_ = last_range_stamp_ = last_magnetic_stamp_ = -1.0;
    state_ = EstimatorState::kInitializing;
    usable_streak_ = poor_streak_ = 0;
    last_usable_stamp_ = -1.0;
    has_previous_yaw_ = false;
    refinement_ = RefinementResult();
    smoother_.reset();
    alias_monitor_.reset();
    alias_ = AliasAssessment();
    altimeter_watch_.reset();
    last_watched_range_stamp_ = -1.0;
    const PriorConfig& p = config_.prior;
    startFromPrior(Eigen::Vector3d(p.x, p.y, p.z), p.yaw_rad,
                   Eigen::Vector4d(p.sigma_xy, p.sigma_xy, p.sigma_z, p.sigma_yaw_rad));
  }

  /*! A new prior (start, initialpose): a fresh cloud from it, and where to start again from. */
  void startFromPrior(const Eigen::Vector3d& position, double yaw, const Eigen::Vector4d& sigma) {
    alias_probes_.reset();
    seed(position, yaw, sigma, false);
    prior_track_.start(position, yaw, sigma);
  }

  /*! Draws a fresh cloud; \p keep_motion keeps each particle's own track, climb, speed and
   *  attitude offsets (re-seeding after a loss), otherwise they come from the configured prior. */
  void seed(const Eigen::Vector3d& position, double yaw, const Eigen::Vector4d& sigma, bool keep_motion) {
    const FilterConfig& f = config_.filter;
    const double attitude_sigma = degToRad(f.attitude_sigma_deg);
    const double offset_bound = degToRad(f.max_attitude_offset_deg);
    for (int i = 0; i < particles_.size(); ++i) {
      particles_.x[i] = position.x() + sigma(0) * rng_.gaussian();
      particles_.y[i] = position.y() + sigma(1) * rng_.gaussian();
      particles_.z[i] = position.z() + sigma(2) * rng_.gaussian();
      particles_.yaw[i] = wrapAngle(yaw + sigma(3) * rng_.gaussian());
      if (!keep_motion) {
        particles_.track[i] = drawInitialTrack();
        particles_.climb[i] = degToRad(f.initial_climb_deg + f.initial_climb_sigma_deg * rng_.gaussian());
        particles_.speed[i] = std::max(0.0, f.initial_speed_mps + f.initial_speed_sigma_mps * rng_.gaussian());
        particles_.roll_offset[i] = clampAttitudeOffset(attitude_sigma * rng_.gaussian(), offset_bound);
        particles_.pitch_offset[i] = clampAttitudeOffset(attitude_sigma * rng_.gaussian(), offset_bound);
      }
      particles_.log_weight[i] = 0.0;
      particles_.weight[i] = 1.0 / particles_.size();
    }
    moments_ = particles_.moments();
  }

  /*! On final the ground track follows the runway whatever the heading: in a crosswind the
   *  nose points into the wind by the crab angle, the track does not. */
  double drawInitialTrack() {
    const FilterConfig& f = config_.filter;
    return wrapAngle(degToRad(f.initial_track_deg + f.initial_track_sigma_deg * rng_.gaussian()));
  }

  bool setCamera(const CameraModel& camera, const Eigen::Isometry3d& base_to_camera, std::string* error) {
    const int window = config_.detector.window_px;
    if (window > std::min(camera.width(), camera.height())) {
      *error = "detector/window_px = " + std::to_string(window) + " is larger than the " +
               std::to_string(camera.width()) + "x" + std::to_string(camera.height()) + " image";
      return false;
    }
    camera_ = camera;
    base_to_camera_ = base_to_camera;
    has_camera_ = true;
    detector_.reserve(camera.width(), camera.height());
    prepareLightField();
    refiner_.setGeometry(camera_, base_to_camera_, config_.runway.beacons);
    hypotheses_.setGeometry(camera_, base_to_camera_, config_.runway.beacons);
    return true;
  }

  bool reconfigure(const EstimatorConfig& requested, std::string* error) {
    EstimatorConfig next = config_;  // the runway, the prior and the seed are not tunables
    next.detector = requested.detector;
    next.filter = requested.filter;
    next.integrity = requested.integrity;
    if (!next.validate(error)) return false;
    if (next.filter.particle_count != config_.filter.particle_count) {
      *error = "filter/particle_count cannot change while running";
      return false;
    }
    if (has_camera_ && next.detector.window_px > std::min(camera_.width(), camera_.height())) {
      *error = "detector/window_px = " + std::to_string(next.detector.window_px) + " is larger than the " +
               std::to_string(camera_.width()) + "x" + std::to_string(camera_.height()) + " image";
      return false;
    }
    config_ = next;
    detector_ = BeaconDetector(config_.detector);
    if (has_camera_) {
      detector_.reserve(camera_.width(), camera_.height());
      prepareLightField();
    }
    motion_ = MotionModel(config_.filter);
    altimeter_ = AltimeterLikelihood(config_.filter);
    heading_ = HeadingLikelihood(config_.filter, config_.runway.azimuth_rad, config_.magnetic_declination_rad);
    integrity_ = IntegrityMonitor(config_.integrity);
    reserveForLights();
    return true;
  }

  /*! The nearest-light field's grids sized for the ideal image and filter/max_distance_px now,
   *  not in the first frame: their first touch costs page faults, 70 ms on a distorted camera's
   *  ideal image in this machine's VM. */
  void prepareLightField() { buildLightField({}); }

  /*! The nearest-light field of \p lights over the ideal image. */
  void buildLightField(const std::vector<Eigen::Vector2d>& lights) {
    light_field_.build(lights, camera_.idealBoundsMin().x(), camera_.idealBoundsMin().y(),
                       camera_.idealBoundsSize().x(), camera_.idealBoundsSize().y(), config_.filter.max_distance_px);
  }

  /*! Every per-light buffer sized for detector/max_detections up front: a frame with more lights
   *  than any before must not allocate in flight. */
  void reserveForLights() {
    const size_t max_lights = static_cast<size_t>(config_.detector.max_detections);
    detections_.reserve(max_lights);
    lights_.reserve(max_lights);
    light_field_.reserve(max_lights);
    refiner_.reserveLights(max_lights);
    integrity_.reserveLights(max_lights);
  }

  InputVerdict addImu(const ImuSample& s) { return imu_.add(s) ? InputVerdict::kAccepted : InputVerdict::kStale; }

  InputVerdict addRange(const RangeSample& s) {
    if (has_range_ && !(s.stamp > range_.stamp)) return InputVerdict::kStale;
    range_ = s;
    has_range_ = true;
    return InputVerdict::kAccepted;
  }

  InputVerdict addMagneticField(const MagneticSample& s) {
    if (has_magnetic_ && !(s.stamp > magnetic_.stamp)) return InputVerdict::kStale;
    magnetic_ = s;
    has_magnetic_ = true;
    return InputVerdict::kAccepted;
  }

  InputVerdict processImage(const GreyImageView& image, FrameResult* result) {
    const auto start = std::chrono::steady_clock::now();
    if (!has_camera_) return InputVerdict::kNoCamera;
    if (image.width != camera_.width() || image.height != camera_.height() ||
        (image.bits_per_pixel != 8 && image.bits_per_pixel != 16) || image.data == nullptr)
      return InputVerdict::kBadImage;
    if (last_frame_stamp_ >= 0.0 && !(image.stamp > last_frame_stamp_)) return InputVerdict::kStale;

    // Attitude at the image's stamp; without it we coast on the last known one, then give up.
    ImuSample attitude;
    const bool imu_fresh = imu_.attitudeAt(image.stamp, config_.filter.imu_max_extrapolation_s, &attitude);
    if (!imu_fresh) {
      if (imu_.empty() || !has_previous_yaw_) return InputVerdict::kNoImu;
      attitude = last_attitude_;
      attitude.stamp = image.stamp;
    }
    const bool imu_timed_out = !imu_fresh && image.stamp - imu_.newestStamp() > config_.filter.imu_timeout_s;

    const Eigen::Matrix3d r_runway_base = enuToRunwayRotation(config_.runway.azimuth_rad) *
                                          attitude.orientation_enu_base.toRotationMatrix();
    const YawPitchRoll imu_ypr = yawPitchRollFromRotation(r_runway_base);
    const double imu_yaw = imu_ypr.yaw;
    const double yaw_change = has_previous_yaw_ && imu_fresh ? wrapAngle(imu_yaw - previous_imu_yaw_) : 0.0;
    const double dt = last_frame_stamp_ >= 0.0 ? image.stamp - last_frame_stamp_ : 0.0;
    prior_track_.advance(image.stamp, yaw_change);

    // Detection, in ideal pixels, and the nearest-light field over the ideal image.
    detector_.detect(image, &detections_);
    lights_.clear();
    for (const Detection& d : detections_)  // blob radii in raw pixels: near enough
      lights_.add(camera_.pixelToIdeal({d.u, d.v}), std::sqrt(d.area_px / kPi), d.amplitude,
                  (Eigen::Matrix2d() << d.spread_uu, d.spread_uv, d.spread_uv, d.spread_vv).finished());
    buildLightField(lights_.ideal);

    const bool coasting = state_ == EstimatorState::kLost || imu_timed_out;
    motion_.predict(dt, yaw_change, coasting ? kLostNoiseScale : 1.0, &particles_, &rng_);
    // Probe for along-runway aliases until the lock has held for a while; afterwards the motion
    // model is the better judge (near the ground a regular row looks the same one spacing on).
    const bool settling =
        state_ != EstimatorState::kTracking || image.stamp - tracking_since_ < config_.filter.injection_confirm_s;
    if (settling && alias_probes_.allows(moments_.pose_covariance.topLeftCorner<2, 2>(), alias_monitor_.aliases()))
      motion_.injectAlongRunway(&particles_, &rng_);

    beacons_.prepare(camera_, base_to_camera_, imu_ypr.roll, imu_ypr.pitch);
    LikelihoodParameters lp;
    lp.p_px = state_ == EstimatorState::kTracking ? config_.filter.robust_p_px : config_.filter.acquisition_p_px;
    lp.q = config_.filter.robust_q;
    lp.gain = config_.filter.likelihood_gain;
    lp.match_radius_px = config_.filter.match_radius_px;
    lp.unexplained_light_cost = config_.filter.unexplained_light_cost;
    if (state_ != EstimatorState::kTracking && !imu_timed_out) proposeFromLights(imu_ypr, lp);
    if (!imu_timed_out) beacons_.accumulate(light_field_, lp, &particles_);
    weighAuxiliarySensors(image.stamp, imu_ypr);

    // While acquiring, temper the update so that competing modes (a beacon row shifted by one
    // spacing looks almost the same) keep particles until the evidence separates them.
    const double temperature =
        state_ == EstimatorState::kTracking
            ? 1.0
            : particles_.temperatureForEss(config_.filter.acquisition_min_ess_ratio * particles_.size());
    const double ess = particles_.normalize(temperature);
    moments_ = particles_.moments(config_.filter.mode_radius_m);
    const BeaconMatch match = beacons_.match(light_field_, moments_.position, moments_.yaw, moments_.attitude_offset,
                                             config_.filter.match_radius_px);
    updateLifecycle(image.stamp, match, imu_timed_out);
    refine(image.stamp, imu_ypr, attitude.roll_pitch_variance, match);
    assessAliases(imu_ypr);
    smooth(image.stamp, imu_ypr);
    watchAltimeter(image.stamp, imu_ypr);

    if (ess < config_.filter.resample_ess_ratio * particles_.size()) {
      particles_.resampleSystematic(&rng_);
      motion_.roughen(moments_, &particles_, &rng_);
    }
    if (refinement_.converged)
      motion_.injectAroundPose(refinement_.pose, refinement_.covariance, imu_ypr.roll, imu_ypr.pitch, &particles_,
                               &rng_);

    previous_imu_yaw_ = imu_yaw;
    has_previous_yaw_ = true;
    last_attitude_ = attitude;
    last_frame_stamp_ = image.stamp;

    fillResult(image.stamp, imu_ypr, attitude.roll_pitch_variance, ess, match, result);
    checkIntegrity(result);
    result->processing_time_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return InputVerdict::kAccepted;
  }

  /*! Acquisition: moves a share of the particles onto poses that two of this frame's lights
   *  imply, within a few sigmas of the cloud (see pose_hypotheses.hpp). */
  void proposeFromLights(const YawPitchRoll& attitude, const LikelihoodParameters& lp) {
    const FilterConfig& f = config_.filter;
    if (static_cast<int>(lights_.size()) < f.min_matched_beacons || !(f.hypothesis_ratio > 0.0)) return;
    const CloudMoments cloud = particles_.moments();
    const Eigen::Matrix4d& c = cloud.pose_covariance;
    HypothesisGate gate;
    gate.center = cloud.position;
    gate.yaw = cloud.yaw;
    gate.radius_xy_m = 3.0 * std::sqrt(c(0, 0) + c(1, 1)) + 20.0;
    gate.radius_z_m = 3.0 * std::sqrt(c(2, 2)) + 5.0;
    gate.radius_yaw_rad = 3.0 * std::sqrt(c(3, 3)) + degToRad(2.0);
    // Far out, a fraction of a degree of pitch moves a two-light pose tens of metres along the
    // line of sight, and the cloud's pitch offset is known to filter/attitude_sigma_deg only: the
    // hypotheses are cast at it and at one and two sigmas either side (distorted seed 2
    // converged 7.5 s after the lights became detectable with one pitch, 2.6 s with five).
    hypothesis_list_.clear();
    const double pitch_sigma = degToRad(f.attitude_sigma_deg);
    for (int k = -kHypothesisPitchSigmas; k <= kHypothesisPitchSigmas; ++k) {
      hypotheses_.generate(lights_.ideal, attitude.roll + cloud.attitude_offset.x(),
                           attitude.pitch + cloud.attitude_offset.y() + k * pitch_sigma, gate, beacons_,
                           light_field_, lp, &pitch_hypotheses_);
      hypothesis_list_.insert(hypothesis_list_.end(), pitch_hypotheses_.begin(), pitch_hypotheses_.end());
    }
    std::sort(hypothesis_list_.begin(), hypothesis_list_.end(),
              [](const PoseHypothesis& a, const PoseHypothesis& b) { return a.log_likelihood > b.log_likelihood; });
    // Only hypotheses that explain the frame as well as a usable estimate would, where the prior
    // allows it, may seed particles: two stray lights (a glint, the sun) imply a pose too. The
    // prior is asked first: it costs no projection of the beacons.
    const PriorGate prior_gate = priorGate();
    hypothesis_list_.erase(std::remove_if(hypothesis_list_.begin(), hypothesis_list_.end(),
                                          [&](const PoseHypothesis& h) {
                                            if (!prior_gate.admits(h.position)) return true;
                                            const Eigen::Vector2d offset(cloud.attitude_offset.x(),
                                                                         h.pitch - attitude.pitch);
                                            const BeaconMatch m = beacons_.match(light_field_, h.position, h.yaw,
                                                                                 offset, f.match_radius_px);
                                            return !isUsable(m);
                                          }),
                           hypothesis_list_.end());
    if (hypothesis_list_.empty()) return;
    const int n = particles_.size();
    const int count = static_cast<int>(f.hypothesis_ratio * n);
    for (int k = 0; k < count; ++k) {
      const PoseHypothesis& h = hypothesis_list_[static_cast<size_t>(k) % hypothesis_list_.size()];
      const int i = std::min(n - 1, static_cast<int>(rng_.uniform() * n));
      particles_.x[i] = h.position.x() + kHypothesisSigmaXyM * rng_.gaussian();
      particles_.y[i] = h.position.y() + kHypothesisSigmaXyM * rng_.gaussian();
      particles_.z[i] = h.position.z() + kHypothesisSigmaZM * rng_.gaussian();
      particles_.yaw[i] = wrapAngle(h.yaw + kHypothesisSigmaYawRad * rng_.gaussian());
      particles_.track[i] = drawInitialTrack();
      // The particle keeps its own attitude offsets: their spread explores the pitch between
      // the hypotheses' steps (giving it the hypothesis' pitch was tried: distorted seed 2 then
      // took 7.7 s).
    }
  }

  /*! Whether the altimeter's latest reading may serve the frame at \p stamp. */
  bool rangeIsFresh(double stamp) const {
    return has_range_ && std::abs(stamp - range_.stamp) <= config_.filter.altimeter_max_age_s;
  }

  /*! The cloud's attitude: its yaw, and the IMU's \p attitude plus its mean offsets. */
  Eigen::Matrix3d cloudRotation(const YawPitchRoll& attitude) const {
    const Eigen::Vector2d& offset = moments_.attitude_offset;
    return rotationFromYawPitchRoll(moments_.yaw, attitude.pitch + offset.y(), attitude.roll + offset.x());
  }

  /*! The estimate's attitude: the fix's when the refinement converged, else the cloud's. */
  Eigen::Matrix3d estimateRotation(const YawPitchRoll& attitude) const {
    const PoseVector& p = refinement_.pose;  // x y z yaw pitch roll
    return refinement_.converged ? rotationFromYawPitchRoll(p(3), p(4), p(5)) : cloudRotation(attitude);
  }

  void weighAuxiliarySensors(double stamp, const YawPitchRoll& attitude) {
    // Each reading is used once: reusing one reading on several frames would count it as
    // independent evidence again and again.
    if (rangeIsFresh(stamp) && range_.stamp > last_range_stamp_) {
      altimeter_.accumulate(range_, attitude.roll, attitude.pitch, stamp - range_.stamp, &particles_);
      last_range_stamp_ = range_.stamp;
    }
    double heading = 0.0;
    if (has_magnetic_ && magnetic_.stamp > last_magnetic_stamp_ &&
        std::abs(stamp - magnetic_.stamp) <= config_.filter.heading_max_age_s &&
        heading_.headingFromField(magnetic_.field_base, attitude.roll, attitude.pitch, &heading)) {
      heading_.accumulate(heading, &particles_);
      last_magnetic_stamp_ = magnetic_.stamp;
    }
  }

  /*! Polishes the estimate on the associated beacons, the attitude included. */
  void refine(double stamp, const YawPitchRoll& attitude, double roll_pitch_variance, const BeaconMatch& match) {
    const FilterConfig& f = config_.filter;
    refinement_ = RefinementResult();
    if (state_ != EstimatorState::kTracking) refiner_.forgetSuspects();
    if (!f.refine || state_ != EstimatorState::kTracking || match.matched < f.min_matched_beacons) return;
    PoseVector prior;
    prior << moments_.position, moments_.yaw, attitude.pitch + moments_.attitude_offset.y(),
        attitude.roll + moments_.attitude_offset.x();
    PoseMatrix covariance = PoseMatrix::Zero();
    covariance.topLeftCorner<4, 4>() = f.refine_prior_inflation * moments_.pose_covariance;
    covariance(4, 4) = moments_.attitude_offset_covariance(1, 1) + roll_pitch_variance;
    covariance(5, 5) = moments_.attitude_offset_covariance(0, 0) + roll_pitch_variance;
    covariance.diagonal().array() += 1e-8;  // a collapsed cloud must not make the prior singular
    PoseRefiner::Options options;
    options.association_radius_px = f.match_radius_px;
    options.centroid_sigma_px = f.centroid_sigma_px;
    options.min_associated = f.min_matched_beacons;
    options.min_relative_amplitude = f.refine_min_relative_amplitude;
    options.outlier_probability = f.refine_outlier_probability;
    options.max_blob_growth = f.refine_max_blob_growth;
    options.max_peer_spread_excess = f.refine_max_peer_spread_excess;
    refinement_ = refiner_.refine(prior, covariance, light_field_, lights_,
                                  rangeIsFresh(stamp) ? &range_ : nullptr, f.altimeter_sigma_m, options);
  }

  /*! The altimeter against the estimate, on tracked frames, each reading once
   *  (altimeter_watch.hpp). */
  void watchAltimeter(double stamp, const YawPitchRoll& attitude) {
    if (state_ != EstimatorState::kTracking) {
      altimeter_watch_.reset();
      return;
    }
    if (!rangeIsFresh(stamp) || !(range_.stamp > last_watched_range_stamp_)) return;
    last_watched_range_stamp_ = range_.stamp;
    Eigen::Isometry3d runway_from_base = Eigen::Isometry3d::Identity();
    runway_from_base.linear() = estimateRotation(attitude);
    runway_from_base.translation() = refinement_.converged ? refinement_.pose.head<3>() : moments_.position;
    altimeter_watch_.add(range_.range - predictedPlaneRange(runway_from_base, range_),
                         config_.filter.altimeter_sigma_m);
  }

  /*! The estimate against the layout's aliases, on tracked frames (alias_monitor.hpp). */
  void assessAliases(const YawPitchRoll& attitude) {
    alias_ = AliasAssessment();
    if (state_ != EstimatorState::kTracking) {
      alias_monitor_.reset();
      return;
    }
    Eigen::Vector3d position = moments_.position;
    double yaw = moments_.yaw;
    Eigen::Vector2d attitude_offset = moments_.attitude_offset;
    if (refinement_.converged) {
      const PoseVector& p = refinement_.pose;  // x y z yaw pitch roll
      position = p.head<3>();
      yaw = p(3);
      attitude_offset = Eigen::Vector2d(clampAttitudeOffset(wrapAngle(p(5) - attitude.roll)),
                                        clampAttitudeOffset(wrapAngle(p(4) - attitude.pitch)));
    }
    alias_ = alias_monitor_.update(position, yaw, attitude.roll, attitude.pitch, attitude_offset, camera_,
                                   base_to_camera_, light_field_, config_.filter.match_radius_px,
                                   1.0 - config_.integrity.confidence);
    if (!alias_.not_ruled_out) alias_probes_.lockVerified();
  }

  static PositionSmootherOptions smootherOptions(const FilterConfig& f) {
    PositionSmootherOptions options;
    options.acceleration_noise_m2ps3 = f.smoother_acceleration_noise_m2ps3;
    options.diffusion_m2ps = f.smoother_diffusion_m2ps;
    options.measured_acceleration_noise_m2ps3 = f.smoother_measured_acceleration_noise_m2ps3;
    options.max_coast_s = f.lost_timeout_s;
    return options;
  }

  /*! Fuses the refined position into the smoothed one. A tracked frame without a refinement
   *  (too few beacons matched for a moment, the first frames of a blackout) coasts the smoother,
   *  for at most filter/lost_timeout_s after the last fix; past that, or once not tracking, the
   *  next refinement starts it afresh. */
  void smooth(double stamp, const YawPitchRoll& attitude) {
    if (!config_.filter.smooth_position) {
      smoother_.reset();
      return;
    }
    // The accelerometer's mean since the last smoothed frame, turned into the runway frame with
    // the fix's attitude (the IMU's heading may be degrees off; the fix's is not), or without a
    // fix the cloud's. A specific force far from 1 g is no aircraft on approach or rollout (an
    // IMU that fills zeros for an acceleration it does not have; a hard touchdown's spike):
    // that frame goes unaided.
    const PoseVector& p = refinement_.pose;  // x y z yaw pitch roll
    Eigen::Vector3d specific_force_base, acceleration;
    const bool measured = smoother_.active() &&
                          imu_.meanSpecificForce(smoother_.stamp(), stamp, &specific_force_base) &&
                          std::abs(specific_force_base.norm() / kStandardGravity - 1.0) < 0.5;
    if (measured) {
      acceleration = estimateRotation(attitude) * specific_force_base - Eigen::Vector3d(0.0, 0.0, kStandardGravity);
    }
    if (!refinement_.converged) {
      if (state_ != EstimatorState::kTracking || !smoother_.coast(stamp, measured ? &acceleration : nullptr))
        smoother_.reset();
      return;
    }
    smoother_.update(stamp, moments_.velocity, moments_.velocity_covariance, p.head<3>(),
                     refinement_.covariance.topLeftCorner<3, 3>(), measured ? &acceleration : nullptr);
  }

  bool isUsable(const BeaconMatch& m) const {
    const FilterConfig& f = config_.filter;
    return m.matched_lights >= f.min_matched_beacons && m.nearest_matched >= f.min_matched_ratio * m.nearest;
  }

  /*! While initialising, the horizontal box within filter/prior_gate_sigmas of the INS prior
   *  carried forward, where a usable pose must lie; after a loss the prior says nothing any more
   *  and the gate is open. Worked out once per frame, asked per pose. */
  struct PriorGate {
    bool open = true;
    Eigen::Vector2d centre = Eigen::Vector2d::Zero(), half_width = Eigen::Vector2d::Zero();
    bool admits(const Eigen::Vector3d& position) const {
      if (open) return true;
      const Eigen::Vector2d offset = position.head<2>() - centre;
      return std::abs(offset.x()) <= half_width.x() && std::abs(offset.y()) <= half_width.y();
    }
  };
  PriorGate priorGate() const {
    PriorGate gate;
    if (state_ != EstimatorState::kInitializing) return gate;
    const PriorPose prior = prior_track_.now(config_.filter);
    gate.open = false;
    gate.centre = prior.position.head<2>();
    gate.half_width = config_.filter.prior_gate_sigmas * prior.sigma.head<2>();
    return gate;
  }

  void updateLifecycle(double stamp, const BeaconMatch& match, bool imu_timed_out) {
    const FilterConfig& f = config_.filter;
    reseeded_ = false;
    // A frame is usable when the estimate explains it, where the prior allows it, and the cloud
    // agrees on one place.
    const bool explains = isUsable(match) && priorGate().admits(moments_.position);
    const bool usable = !imu_timed_out && explains && moments_.mode_mass >= f.min_mode_mass;
    usable_streak_ = usable ? usable_streak_ + 1 : 0;
    if (usable) last_usable_stamp_ = stamp;
    const bool lights_present = static_cast<int>(detections_.size()) >= f.min_matched_beacons;
    // Poor is an estimate that does not explain the lights. A cloud that explains them but still
    // spreads along the runway (far out) is converging: re-seeding it for that started it over
    // every 0.4 s and held default seed 3 in INITIALIZING for 8 s.
    poor_streak_ = (!explains && lights_present) ? poor_streak_ + 1 : 0;

    switch (state_) {
      case EstimatorState::kTracking:
        if (imu_timed_out || (!usable && stamp - last_usable_stamp_ > f.lost_timeout_s)) {
          state_ = EstimatorState::kLost;
          alias_probes_.lockLost();
          poor_streak_ = 0;
        }
        break;
      case EstimatorState::kInitializing:
      case EstimatorState::kLost:
        if (usable_streak_ >= f.acquire_frames) {
          state_ = EstimatorState::kTracking;
          tracking_since_ = stamp;
        } else if (poor_streak_ >= f.reseed_frames) {
          reseedAroundEstimate();
          poor_streak_ = 0;
        }
        break;
    }
  }

  /*! Lights are in view but the cloud does not explain them: spread it out again. While still
   *  initialising, from the prior carried forward (far out, on a nearly flat likelihood, the
   *  cloud may have wandered off along the runway, its attitude offsets with it); after a loss,
   *  around where it believes it is, keeping each particle's motion. */
  void reseedAroundEstimate() {
    if (state_ == EstimatorState::kInitializing) {
      const PriorPose prior = prior_track_.now(config_.filter);
      seed(prior.position, prior.yaw, prior.sigma, false);
    } else {
      const Eigen::Matrix4d& c = moments_.pose_covariance;
      const double growth = config_.filter.lost_spread_growth;
      const Eigen::Vector4d sigma(std::max(kReseedMinSigmaXyM, growth * std::sqrt(c(0, 0))),
                                  std::max(kReseedMinSigmaXyM, growth * std::sqrt(c(1, 1))),
                                  std::max(kReseedMinSigmaZM, growth * std::sqrt(c(2, 2))),
                                  std::max(kReseedMinSigmaYawRad, growth * std::sqrt(c(3, 3))));
      seed(moments_.position, moments_.yaw, sigma, true);
    }
    reseeded_ = true;
  }

  void fillResult(double stamp, const YawPitchRoll& attitude, double roll_pitch_variance, double ess,
                  const BeaconMatch& match, FrameResult* r) const {
    r->stamp = stamp;
    r->state = state_;
    Eigen::Matrix<double, 6, 6>& cov = r->pose.covariance;
    cov.setZero();
    if (refinement_.converged) {
      const PoseVector& p = refinement_.pose;
      r->pose.position = p.head<3>();
      r->pose.orientation = Eigen::Quaterniond(rotationFromYawPitchRoll(p(3), p(4), p(5)));
      // PoseVector order (x y z yaw pitch roll) -> ROS order (x y z roll pitch yaw).
      const int ros_index[6] = {0, 1, 2, 5, 4, 3};
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) cov(ros_index[i], ros_index[j]) = refinement_.covariance(i, j);
      // The smoothed position replaces the fix, but the covariance stays the fix's: the fixes'
      // errors are correlated over seconds (the IMU's attitude error, gusts), so the smoother's
      // own covariance, which takes them as independent, would be several times too small.
      if (config_.filter.smooth_position) {
        r->pose.position = smoother_.position();
        // Where the smoothed position and the fix disagree, the truth may be at either: the
        // covariance must reach the fix (a smoother coasting on a wrong velocity drifts away).
        const Eigen::Vector3d disagreement = smoother_.position() - p.head<3>();
        cov.topLeftCorner<3, 3>() += disagreement * disagreement.transpose();
      }
      // The fix is only as sure as the cloud it was polished from: fresh from acquisition the
      // cloud still spreads over metres that a fix of a dozen lights claims to know to decimetres.
      const int ros_axes[4] = {0, 1, 2, 5};  // the cloud's x y z yaw in the ROS order
      for (int k = 0; k < 4; ++k) {
        const double cloud_variance = moments_.pose_covariance(k, k);
        const int a = ros_axes[k];
        if (!(cloud_variance > cov(a, a))) continue;
        const double scale = std::sqrt(cloud_variance / std::max(cov(a, a), 1e-12));
        cov.row(a) *= scale;
        cov.col(a) *= scale;
      }
    } else {
      r->pose.position = moments_.position;
      r->pose.orientation = Eigen::Quaterniond(cloudRotation(attitude));
      const Eigen::Matrix4d& c4 = moments_.pose_covariance;  // x y z yaw
      cov.topLeftCorner<3, 3>() = c4.topLeftCorner<3, 3>();
      cov.block<3, 1>(0, 5) = c4.block<3, 1>(0, 3);
      cov.block<1, 3>(5, 0) = c4.block<1, 3>(3, 0);
      cov(5, 5) = c4(3, 3);
      cov(3, 3) = moments_.attitude_offset_covariance(0, 0) + roll_pitch_variance;
      cov(4, 4) = moments_.attitude_offset_covariance(1, 1) + roll_pitch_variance;
      cov(3, 4) = cov(4, 3) = moments_.attitude_offset_covariance(0, 1);
      // A smoother that coasted through this frame (smooth()) knows the position better than the
      // cloud's mean; the covariance stays the cloud's and must reach that mean too.
      if (config_.filter.smooth_position && smoother_.active() && smoother_.stamp() == stamp) {
        r->pose.position = smoother_.position();
        const Eigen::Vector3d disagreement = smoother_.position() - moments_.position;
        cov.topLeftCorner<3, 3>() += disagreement * disagreement.transpose();
      }
    }
    // An alias not ruled out at the integrity risk is part of the uncertainty. Without a fresh
    // altimeter reading its height is too: far out, a pose shifted along the line of sight sees
    // the beacons at nearly the same angles from a height scaled with its range, and dead_beacons
    // seed 8 tracked one 120-200 m behind and 10-16 m low with a height sigma of 1.5 m.
    cov.topLeftCorner<2, 2>() += alias_.spread;
    // With a fresh reading, an altimeter that keeps disagreeing leaves the height as unsure as
    // the disagreement (altimeter_watch.hpp): the estimate or the sensor is wrong, and nothing
    // here says which.
    const Eigen::Vector2d from_beacons = r->pose.position.head<2>() - beacons_.centre();
    const double beacon_range = from_beacons.norm();
    if (rangeIsFresh(stamp)) {
      const double disagreement = altimeter_watch_.persistentDisagreement();
      cov(2, 2) += disagreement * disagreement;
    } else if (beacon_range > 0.0) {
      const Eigen::Vector2d away = from_beacons / beacon_range;
      const double depression = std::max(0.0, r->pose.position.z()) / beacon_range;
      cov(2, 2) += depression * depression * away.dot(alias_.spread * away);
    }
    r->alias_probability = alias_.probability;
    r->velocity_runway = moments_.velocity;
    r->velocity_covariance = moments_.velocity_covariance;
    r->effective_sample_size = ess;
    r->visible_beacons = match.visible;
    r->matched_beacons = match.matched;
    r->mean_match_distance_px = match.mean_matched_distance_px;
    r->refinement_outliers = refinement_.outliers;
    r->distance_to_landing_point_m = r->pose.position.head<2>().norm();
    r->reseeded = reseeded_;
  }

  /*! The residual test belongs to the fix: only at the least-squares pose of these lights do the
   *  residuals have 2 n - 6 degrees of freedom. The published attitude is the fix's, but the
   *  published position may be the smoothed one, metres away far out, which would alarm on
   *  fault-free frames. */
  void checkIntegrity(FrameResult* r) const {
    Eigen::Isometry3d runway_to_base = Eigen::Isometry3d::Identity();
    runway_to_base.linear() = r->pose.orientation.normalized().toRotationMatrix();
    runway_to_base.translation() =
        refinement_.converged ? Eigen::Vector3d(refinement_.pose.head<3>()) : r->pose.position;
    const bool tracking = state_ == EstimatorState::kTracking;
    r->integrity = integrity_.evaluate(tracking, tracking ? r->stamp - tracking_since_ : 0.0, runway_to_base,
                                       r->pose.covariance.topLeftCorner<3, 3>(), camera_, base_to_camera_,
                                       config_.runway.beacons, lights_.ideal, config_.filter.match_radius_px);
    if (r->integrity.integrity_ok && alias_.not_ruled_out) {
      r->integrity.integrity_ok = false;
      r->integrity.verdict = IntegrityVerdict::kAliasNotRuledOut;
    }
  }

  void particlePoses(std::vector<Eigen::Vector3d>* positions, std::vector<double>* yaws) const {
    positions->resize(static_cast<size_t>(particles_.size()));
    yaws->resize(static_cast<size_t>(particles_.size()));
    for (int i = 0; i < particles_.size(); ++i) {
      (*positions)[i] = Eigen::Vector3d(particles_.x[i], particles_.y[i], particles_.z[i]);
      (*yaws)[i] = particles_.yaw[i];
    }
  }

  double lastStamp() const {
    return std::max({last_frame_stamp_, imu_.newestStamp(), has_range_ ? range_.stamp : -1.0,
                     has_magnetic_ ? magnetic_.stamp : -1.0});
  }

  EstimatorConfig config_;
  CameraModel camera_;
  Eigen::Isometry3d base_to_camera_ = Eigen::Isometry3d::Identity();
  bool has_camera_ = false;

  BeaconDetector detector_;
  NearestLightField light_field_;
  BeaconLikelihood beacons_;
  MotionModel motion_;
  AltimeterLikelihood altimeter_;
  HeadingLikelihood heading_;
  IntegrityMonitor integrity_;
  ParticleSet particles_;
  CloudMoments moments_;
  FastRandom rng_;
  ImuBuffer imu_;

  std::vector<Detection> detections_;
  FrameLights lights_;  // the detections in ideal pixels, with their blobs' sizes and amplitudes
  PoseHypothesisGenerator hypotheses_{kHypothesisLights, kHypothesisCount};
  std::vector<PoseHypothesis> hypothesis_list_;   // this frame's, over every pitch, best first
  std::vector<PoseHypothesis> pitch_hypotheses_;  // one pitch's
  PoseRefiner refiner_;
  RefinementResult refinement_;
  AliasMonitor alias_monitor_;
  AliasAssessment alias_;
  AliasProbeGate alias_probes_;
  AltimeterWatch altimeter_watch_;
  double last_watched_range_stamp_ = -1.0;
  PositionSmoother smoother_;
  PriorTrack prior_track_;
  RangeSample range_;
  MagneticSample magnetic_;
  bool has_range_ = false, has_magnetic_ = false;
  double last_range_stamp_ = -1.0, last_magnetic_stamp_ = -1.0, last_frame_stamp_ = -1.0;

  EstimatorState state_ = EstimatorState::kInitializing;
  int usable_streak_ = 0, poor_streak_ = 0;
  double last_usable_stamp_ = -1.0;
  double tracking_since_ = -1.0;
  bool reseeded_ = false;
  ImuSample last_attitude_;
  double previous_imu_yaw_ = 0.0;
  bool has_previous_yaw_ = false;
};

LandingEstimator::LandingEstimator(const EstimatorConfig& config) : impl_(std::make_unique<Impl>(config)) {}
LandingEstimator::~LandingEstimator() = default;

bool LandingEstimator::setCamera(const CameraModel& camera, const Eigen::Isometry3d& base_to_camera,
                                 std::string* error) {
  return impl_->setCamera(camera, base_to_camera, error);
}
bool LandingEstimator::hasCamera() const { return impl_->has_camera_; }
InputVerdict LandingEstimator::addImu(const ImuSample& s) { return impl_->addImu(s); }
InputVerdict LandingEstimator::addRange(const RangeSample& s) { return impl_->addRange(s); }
InputVerdict LandingEstimator::addMagneticField(const MagneticSample& s) { return impl_->addMagneticField(s); }
InputVerdict LandingEstimator::processImage(const GreyImageView& image, FrameResult* result) {
  return impl_->processImage(image, result);
}
void LandingEstimator::reseed(const Eigen::Vector3d& position, double yaw_rad, const Eigen::Vector4d& sigma) {
  impl_->startFromPrior(position, yaw_rad, sigma);
  impl_->state_ = EstimatorState::kInitializing;
  impl_->usable_streak_ = impl_->poor_streak_ = 0;
}
void LandingEstimator::reset() { impl_->reset(); }
bool LandingEstimator::reconfigure(const EstimatorConfig& config, std::string* error) {
  return impl_->reconfigure(config, error);
}
EstimatorState LandingEstimator::state() const { return impl_->state_; }
const std::vector<Detection>& LandingEstimator::lastDetections() const { return impl_->detections_; }
void LandingEstimator::particlePoses(std::vector<Eigen::Vector3d>* positions, std::vector<double>* yaws) const {
  impl_->particlePoses(positions, yaws);
}
double LandingEstimator::lastStamp() const { return impl_->lastStamp(); }
const EstimatorConfig& LandingEstimator::config() const { return impl_->config_; }
const CameraModel& LandingEstimator::camera() const { return impl_->camera_; }
const Eigen::Isometry3d& LandingEstimator::baseToCamera() const { return impl_->base_to_camera_; }

}  // namespace beacon_landing
