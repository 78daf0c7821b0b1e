#pragma once
/*! \file estimator_reconfigure.hpp
 *  dynamic_reconfigure for the estimator's tunables (cfg/LandingEstimator.cfg). The server is
 *  seeded from the running configuration, so it starts with the loaded parameters rather than
 *  the .cfg's defaults. Each request goes to an apply function that validates it as at start and
 *  either takes it or refuses it; a refused request is answered with the running values.
 *
 *  The server lives on the node handle given here; on the nodelet's (single-threaded) private
 *  node handle its service callback is serialised with the image callback, so a new
 *  configuration always takes effect between two frames.
 */

#include <beacon_landing/LandingEstimatorConfig.h>
#include <boost/thread/recursive_mutex.hpp>
#include <dynamic_reconfigure/server.h>
#include <ros/node_handle.h>

#include <functional>
#include <memory>
#include <string>

#include "beacon_landing/core/estimator_config.hpp"

namespace beacon_landing {

/*! The .cfg's values copied into \p core (only the tunables), and back. */
void fromReconfigure(const LandingEstimatorConfig& request, EstimatorConfig* core);
void toReconfigure(const EstimatorConfig& core, LandingEstimatorConfig* request);

class EstimatorReconfigure {
 public:
  /*! Takes \p config (a full configuration) or returns false and names the problem in \p error. */
  using Apply = std::function<bool(const EstimatorConfig& config, std::string* error)>;
  /*! Told of each outcome: the error, or empty when a request was taken. */
  using Report = std::function<void(const std::string& error)>;

  EstimatorReconfigure(const ros::NodeHandle& private_nh, const EstimatorConfig& running, Apply apply,
                       Report report);

 private:
  void onRequest(LandingEstimatorConfig& request, uint32_t level);

  EstimatorConfig running_;
  Apply apply_;
  Report report_;
  bool seeded_ = false;
  // Ours, so that seeding the server with the running values (updateConfig) holds the lock a
  // request takes: a server with a mutex of its own warns about that at every start.
  boost::recursive_mutex mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<LandingEstimatorConfig>> server_;
};

}  // namespace beacon_landing
