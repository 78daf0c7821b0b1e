#pragma once
/*! \file pose_refiner.hpp
 *  Local refinement of the particle filter's estimate: with the beacons associated to their
 *  nearest lights under the estimate's projection, a few robust Gauss-Newton steps over the full
 *  6-DoF pose fit the reprojections to sub-pixel level. Unlike the particles, the refinement
 *  also moves roll and pitch, within the IMU's uncertainty, which is how the estimator learns the
 *  IMU's slowly varying attitude error (a few tenths of a degree shift the picture by metres at
 *  long range). Priors on every axis keep it well posed when few beacons are matched.
 *  A light found not its beacon's stays suspect from frame to frame (a hot spot merged into a
 *  blob stays merged for seconds): the next fits leave it out until it agrees with them again.
 */

#include <Eigen/Core>
#include <vector>

#include "beacon_landing/core/camera_model.hpp"
#include "beacon_landing/core/frame_lights.hpp"
#include "beacon_landing/core/nearest_light_field.hpp"
#include "beacon_landing/core/sensor_samples.hpp"

namespace beacon_landing {

/*! Pose parameters, order x, y, z, yaw, pitch, roll (runway frame, Z-Y-X attitude). */
using PoseVector = Eigen::Matrix<double, 6, 1>;
using PoseMatrix = Eigen::Matrix<double, 6, 6>;

struct RefinementResult {
  bool converged = false;
  int associated = 0;            // beacons used
  int outliers = 0;              // of the beacons associated at first, left out by the outlier test
                                 // (this frame's, and the suspects of earlier frames still out)
  PoseVector pose = PoseVector::Zero();
  PoseMatrix covariance = PoseMatrix::Identity();
  double rms_residual_px = 0.0;  // of the associated beacons after refinement
};

class PoseRefiner {
 public:
  struct Options {
    double association_radius_px = 3.0;
    double huber_px = 1.0;             // residuals beyond this are down-weighted
    double centroid_sigma_px = 0.3;    // detector centroid noise, for the covariance
    /*! A light fainter than this fraction of the median amplitude of the associated lights is
     *  not a beacon's (filter/refine_min_relative_amplitude). */
    double min_relative_amplitude = 0.2;
    /*! A beacon whose residual stands out of the others' scatter with a probability below this
     *  (over all the associated beacons) is dropped and the fit redone, the worst first
     *  (filter/refine_outlier_probability; 0: never). */
    double outlier_probability = 0.2;
    int max_outliers = 3;  // at most this many dropped per frame
    /*! Where the outlier test does not run (close in), a light whose blob radius exceeds what
     *  the associated lights' radii give at its range by more than this factor is left out
     *  (filter/refine_max_blob_growth; 0: never). */
    double max_blob_growth = 1.25;
    /*! A light whose blob's second moments exceed another associated light's at nearly the same
     *  range (within 5 %), along some direction, by more than this fraction of that light's
     *  mean variance (plus 0.1 px^2; only where that variance is at least 1.5 px^2) is left
     *  out: beacons of one power at one range give the same blob, and a hot spot merged into one
     *  draws it out towards itself (filter/refine_max_peer_spread_excess; 0: never). */
    double max_peer_spread_excess = 0.5;
    int min_associated = 4;
    int iterations = 5;
  };

  void setGeometry(const CameraModel& camera, const Eigen::Isometry3d& base_to_camera,
                   const std::vector<Eigen::Vector2d>& beacons);
  /*! Sizes the per-light scratch for up to \p max_lights lights: refine() then never allocates. */
  void reserveLights(size_t max_lights) { claimants_.reserve(max_lights); }
  /*! Clears the suspects (a new track: the lights the old one judged may be honest on this one). */
  void forgetSuspects();

  /*! Refines \p prior (mean and covariance of the same six parameters) against the lights of
   *  \p field (ideal pixels; \p lights in the field's order). An altimeter range is optional.
   *  Remembers the beacons whose lights the outlier test leaves out, for the next frames. */
  RefinementResult refine(const PoseVector& prior, const PoseMatrix& prior_covariance,
                          const NearestLightField& field, const FrameLights& lights, const RangeSample* range,
                          double altimeter_sigma_m, const Options& options);

 private:
  /*! Each beacon's light under \p prior_view, or -1: the association rules of refine(). Returns
   *  the number of beacons associated. */
  int associate(const Eigen::Isometry3d& prior_view, const NearestLightField& field, const FrameLights& lights,
                 const Options& options) const;
  /*! Leaves out of association_ the beacons whose light is larger than its range gives (close
   *  in, Options::max_blob_growth) or than a peer's at the same range (at any range, blobs
   *  large enough, Options::max_peer_spread_excess); returns how many. */
  int dropOversizedBlobs(const Eigen::Isometry3d& prior_view, const FrameLights& lights, const Options& options) const;
  /*! The peer test of dropOversizedBlobs, over the lights it collected; returns how many. */
  int dropMergedPeers(const Options& options) const;
  /*! The runway-to-camera transform of \p pose: one per pose, not per beacon (its rotation
   *  takes three sines and cosines). */
  Eigen::Isometry3d runwayToCamera(const PoseVector& pose) const;
  /*! The view of a pose and of its twelve central-difference neighbours (for the Jacobians). */
  struct Views {
    Eigen::Isometry3d view, plus[6], minus[6];
  };
  Views views(const PoseVector& pose) const;
  /*! The residual (projection minus \p light, ideal pixels) of \p beacon and its Jacobian;
   *  false when the beacon is behind the camera. */
  bool beaconResidual(const Views& v, size_t beacon, const Eigen::Vector2d& light, Eigen::Vector2d* residual,
                      Eigen::Matrix<double, 2, 6>* jacobian) const;
  static double huberWeight(const Eigen::Vector2d& residual, const Options& options);
  struct Fit {
    PoseVector pose = PoseVector::Zero();
    PoseMatrix information = PoseMatrix::Identity();
    double rms_residual_px = 0.0;
    double chi_square_px = 0.0;  // sum of the Huber-weighted squared residuals, px^2
  };
  /*! Gauss-Newton from \p start on the \p associated beacons (association_), the prior and the
   *  range. */
  bool solve(const PoseVector& start, const PoseVector& prior, const PoseMatrix& prior_information, int associated,
             const FrameLights& lights, const RangeSample* range, double altimeter_sigma_m, const Options& options,
             Fit* fit) const;
  /*! What the outlier test judges the beacons of a fit by (worstOutlier, readmitSuspects). */
  struct OutlierTest {
    bool applicable = false;  // far out, where one scatter judges every light
    Views views;              // of the fit's pose
    PoseMatrix covariance = PoseMatrix::Identity();
    double chi_square_px = 0.0;
    int associated = 0;       // beacons in the fit
  };
  OutlierTest outlierTest(const Fit& fit, int associated, const Options& options) const;
  /*! How far \p beacon's light stands out of the scatter of the fit's other beacons, over the
   *  F test's critical value at \p tail (above 1: beyond it); \p in_fit: whether the light is
   *  one of the fit's. Negative when the beacon cannot be judged. */
  double outlierRatio(const OutlierTest& test, size_t beacon, const Eigen::Vector2d& light, bool in_fit,
                      double tail, const Options& options) const;
  /*! Of the \p associated beacons, the one whose residual stands out most from the others'
   *  scatter, if beyond options.outlier_probability; else -1. */
  int worstOutlier(const Fit& fit, int associated, const FrameLights& lights, const Options& options) const;
  /*! Moves the suspects' lights out of association_ (into suspect_light_), leaving at least half
   *  of the \p associated beacons in; returns how many. */
  int setAsideSuspects(int associated, const Options& options);
  /*! Puts back into association_ the set-aside lights that \p fit's test finds consistent (all of
   *  them where the test does not run), clearing their suspicion; returns how many. */
  int readmitSuspects(const Fit& fit, int associated, const FrameLights& lights, const Options& options);
  /*! Ideal-pixel projection of \p beacon through \p runway_to_camera; false when behind the
   *  camera. */
  bool project(const Eigen::Isometry3d& runway_to_camera, const Eigen::Vector2d& beacon, Eigen::Vector2d* pixel) const;
  double predictedRange(const PoseVector& pose, const RangeSample& range) const;

  const CameraModel* camera_ = nullptr;
  Eigen::Isometry3d base_to_camera_ = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector2d> beacons_;
  std::vector<char> suspect_;  // per beacon: its light was found not its own, and not yet again
  // Scratch of refine(), kept so that a frame does not allocate.
  mutable std::vector<int> association_;
  std::vector<int> suspect_light_;  // per beacon: the light set aside this frame, or -1
  mutable std::vector<int> claimants_;  // per light: beacons that fall on it
  mutable std::vector<double> associated_amplitudes_;
  // Per associated beacon: log range, log blob radius, their pairwise slopes (dropOversizedBlobs).
  mutable std::vector<double> blob_log_depth_, blob_log_radius_, blob_scratch_;
  mutable std::vector<int> blob_beacon_;
  mutable std::vector<Eigen::Matrix2d> blob_spread_;
};

}  // namespace beacon_landing
