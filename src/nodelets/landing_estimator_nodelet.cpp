// beacon_landing/LandingEstimatorNodelet: the landing estimator in a nodelet manager.
#include <nodelet/nodelet.h>

#include <memory>
#include <pluginlib/class_list_macros.hpp>

#include "beacon_landing/ros/landing_estimator_ros.hpp"

namespace beacon_landing {

class LandingEstimatorNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    estimator_ = std::make_unique<LandingEstimatorRos>(getNodeHandle(), getPrivateNodeHandle(), getName());
    // A bad parameter has been logged by start(); the nodelet stays loaded but idle so that the
    // manager and its other nodelets keep running.
    if (!estimator_->start()) estimator_.reset();
  }

  std::unique_ptr<LandingEstimatorRos> estimator_;
};

}  // namespace beacon_landing

PLUGINLIB_EXPORT_CLASS(beacon_landing::LandingEstimatorNodelet, nodelet::Nodelet)
