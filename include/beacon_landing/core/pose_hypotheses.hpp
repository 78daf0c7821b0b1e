#pragma once
/*! \file pose_hypotheses.hpp
 *  Data-driven proposals for acquisition ("sensor resetting"). With roll and pitch from the IMU,
 *  two lights that are the images of two known beacons fix the whole pose: their rays hit the
 *  runway plane at two points whose separation gives the height, whose direction gives the yaw,
 *  and whose position gives the translation. Enumerating light pairs against beacon pairs, gating
 *  by the prior and scoring with the beacon likelihood finds the true pose among the aliases of
 *  a regular layout, which random particles from a 100 m prior almost never hit.
 */

#include <Eigen/Geometry>
#include <vector>

#include "beacon_landing/core/beacon_likelihood.hpp"
#include "beacon_landing/core/camera_model.hpp"
#include "beacon_landing/core/particle_set.hpp"

namespace beacon_landing {

struct PoseHypothesis {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // base frame in the runway frame
  double yaw = 0.0;
  double pitch = 0.0;  // the base frame's pitch the lights' rays were cast with
  double log_likelihood = 0.0;
};

/*! Where hypotheses may lie: around the cloud's mean, a few of its sigmas wide. */
struct HypothesisGate {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  double radius_xy_m = 300.0;
  double radius_z_m = 30.0;
  double radius_yaw_rad = 0.3;
};

class PoseHypothesisGenerator {
 public:
  /*! \p max_lights strongest lights are paired (pairs grow quadratically); \p max_hypotheses best
   *  are kept. */
  PoseHypothesisGenerator(int max_lights, int max_hypotheses);

  void setGeometry(const CameraModel& camera, const Eigen::Isometry3d& base_to_camera,
                   const std::vector<Eigen::Vector2d>& beacons);

  /*! Hypotheses from this frame's \p lights (ideal pixels, strongest first), best first. */
  void generate(const std::vector<Eigen::Vector2d>& lights, double roll, double pitch,
                const HypothesisGate& gate, const BeaconLikelihood& likelihood,
                const NearestLightField& field, const LikelihoodParameters& parameters,
                std::vector<PoseHypothesis>* hypotheses);

 private:
  int max_lights_;
  int max_hypotheses_;
  const CameraModel* camera_ = nullptr;
  Eigen::Isometry3d base_to_camera_ = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector2d> beacons_;
  std::vector<Eigen::Vector2d> ground_slopes_;  // per light: ray xy per metre of drop, level frame
  ParticleSet candidates_;                      // scored in one batch by the beacon likelihood
};

}  // namespace beacon_landing
