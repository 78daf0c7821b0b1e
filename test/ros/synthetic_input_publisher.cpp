// Publishes the SyntheticScene for the rostests: static tf, IMU (100 Hz), altimeter (20 Hz),
// camera image + camera_info (10 Hz). The runway comes from the same private parameters as the
// estimator's (runway/azimuth_deg, runway/beacons), so the scene matches its configuration.
// Publishing starts once the estimator subscribes to the image, so no frame goes unseen.
// ~faulty_first_s (default 0): for that long the input is bad (images without camera_info, IMU
// with a NaN rate), then good, for bad_input.test.
#include <image_transport/image_transport.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/Range.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include <algorithm>
#include <limits>

#include "beacon_landing/params/config_loader.hpp"
#include "beacon_landing/ros/node_handle_parameter_reader.hpp"
#include "synthetic_scene.hpp"

namespace {

constexpr double kImuRateHz = 100.0;
constexpr int kImuTicksPerFrame = 10;
constexpr int kImuTicksPerRange = 5;

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "synthetic_input");
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  beacon_landing::EstimatorConfig config;
  std::string error;
  if (!beacon_landing::loadEstimatorConfig(beacon_landing::NodeHandleParameterReader(private_nh), &config,
                                           &error)) {
    ROS_FATAL("synthetic_input: %s", error.c_str());
    return 1;
  }
  const beacon_landing::test::SyntheticScene scene(config.runway,
                                                   private_nh.param<std::string>("base_frame", "base_link"));

  tf2_ros::StaticTransformBroadcaster static_tf;
  static_tf.sendTransform(scene.staticTransforms());
  image_transport::ImageTransport image_transport(nh);
  image_transport::CameraPublisher camera_pub = image_transport.advertiseCamera("camera/image_raw", 5);
  ros::Publisher imu_pub = nh.advertise<sensor_msgs::Imu>("imu/data", 100);
  ros::Publisher range_pub = nh.advertise<sensor_msgs::Range>("altimeter", 10);
  const double faulty_first_s = private_nh.param("faulty_first_s", 0.0);
  // The image alone, without its camera_info, while the input is faulty.
  ros::Publisher image_only_pub;
  if (faulty_first_s > 0.0) image_only_pub = nh.advertise<sensor_msgs::Image>("camera/image_raw", 5);

  ros::Time start;
  long tick = 0;
  const ros::Timer timer = nh.createTimer(ros::Duration(1.0 / kImuRateHz), [&](const ros::TimerEvent&) {
    if (start.isZero()) {
      if (camera_pub.getNumSubscribers() == 0 || imu_pub.getNumSubscribers() == 0) return;
      start = ros::Time::now();
    }
    const ros::Time now = ros::Time::now();
    // The approach starts when the input turns good.
    const double elapsed = (now - start).toSec();
    const bool faulty = elapsed < faulty_first_s;
    const double t = std::max(0.0, elapsed - faulty_first_s);
    sensor_msgs::Imu imu = scene.imu(t, now);
    if (faulty) imu.angular_velocity.x = std::numeric_limits<double>::quiet_NaN();
    imu_pub.publish(imu);
    if (tick % kImuTicksPerRange == 0) range_pub.publish(scene.altimeter(t, now));
    if (tick % kImuTicksPerFrame == 0) {
      if (faulty) {
        image_only_pub.publish(scene.image(t, now));
      } else {
        camera_pub.publish(scene.image(t, now), scene.cameraInfo(now));
      }
    }
    ++tick;
  });
  ros::spin();
  return 0;
}
