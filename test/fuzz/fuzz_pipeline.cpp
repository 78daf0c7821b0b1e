// libFuzzer harness (issue 6): the whole EstimatorPipeline (adapters, tf lookups, time-jump
// resets, the core estimator) with a tf2::BufferCore holding the synthetic scene's static
// transforms. The bytes are a stream: each step picks the next message (IMU, altimeter,
// magnetometer, image + camera_info, initialpose, or a time step), the scene gives a consistent
// message for the current time, and the bytes then overwrite fields with hostile values.
// Nothing may crash, throw out of the pipeline or trip a sanitizer.
// Build and run: scripts/run_fuzz.sh
#include <cmath>
#include <cstdlib>
#include <memory>

#include "beacon_landing/core/geometry.hpp"
#include "beacon_landing/ros/estimator_pipeline.hpp"
#include "fuzz_messages.hpp"

using namespace beacon_landing;

namespace {

EstimatorConfig config() {
  EstimatorConfig c;
  c.runway.azimuth_rad = degToRad(75.0);
  c.runway.beacons = {{-300, 0}, {-150, 0}, {0, 15}, {0, -15}, {300, 15}, {300, -15}, {600, 15}, {600, -15}};
  c.filter.particle_count = 200;  // fewer than in flight, for executions per second
  c.prior.x = -1060.0;
  c.prior.y = 30.0;
  c.prior.z = 56.0;
  return c;
}

struct World {
  test::SyntheticScene scene{config().runway, "base_link"};
  std::shared_ptr<tf2::BufferCore> tf = std::make_shared<tf2::BufferCore>();
  World() {
    for (const auto& transform : scene.staticTransforms()) tf->setTransform(transform, "fuzz", true);
  }
};

const World& world() {
  static const World* w = new World();
  return *w;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  const World& w = world();
  PipelineOptions options;
  if (in.ConsumeBool()) {
    options.has_camera_fallback = true;
    options.camera_tf_wait_s = in.ConsumeFloatingPointInRange<double>(0.0, 3.0);
  }
  unsigned long reports = 0;
  EstimatorPipeline pipeline(config(), options, w.tf,
                             [&reports](const std::string&, const std::string&) { ++reports; });
  pipeline.setNoticeHandler([&reports](const std::string&, const std::string&) { ++reports; });

  double t = 0.0;
  double offset = 1000.0;
  int images = 0;
  for (int step = 0; step < 400 && in.remaining_bytes() > 0; ++step) {
    const ros::Time stamp(offset + t);
    switch (in.ConsumeIntegralInRange<int>(0, 9)) {
      case 0: case 1: case 2: {  // IMU, the most frequent input
        sensor_msgs::Imu msg = w.scene.imu(t, stamp);
        if (in.ConsumeBool()) fuzz::mutate(in, &msg);
        pipeline.onImu(msg);
        break;
      }
      case 3: {
        sensor_msgs::Range msg = w.scene.altimeter(t, stamp);
        if (in.ConsumeBool()) fuzz::mutate(in, &msg);
        pipeline.onRange(msg);
        break;
      }
      case 4: pipeline.onMagneticField(fuzz::magneticField(in, w.scene.imu(t, stamp))); break;
      case 5: {
        if (images >= 4) break;  // bounds the time per input (a frame costs milliseconds under ASan)
        ++images;
        sensor_msgs::CameraInfo info = w.scene.cameraInfo(stamp);
        sensor_msgs::Image image = w.scene.image(t, stamp);
        if (in.ConsumeBool()) fuzz::mutate(in, &info);
        if (in.ConsumeBool()) fuzz::mutate(in, &image);
        FrameResult result;
        pipeline.onImage(image, info, &result);
        break;
      }
      case 6: {
        geometry_msgs::PoseWithCovarianceStamped msg;
        msg.header.stamp = stamp;
        msg.header.frame_id = "runway";
        msg.pose.pose.position.x = -1000 + 50 * t;
        msg.pose.pose.position.z = 52;
        msg.pose.pose.orientation.w = 1.0;
        msg.pose.covariance[0] = msg.pose.covariance[7] = msg.pose.covariance[14] = 4.0;
        msg.pose.covariance[35] = 0.01;
        if (in.ConsumeBool()) fuzz::mutate(in, &msg);
        pipeline.onInitialPose(msg);
        break;
      }
      case 7:  // time: forward, backward (bag loop), or a jump on the message clock
        switch (in.ConsumeIntegralInRange<int>(0, 3)) {
          case 0: t = std::max(0.0, t - in.ConsumeFloatingPointInRange<double>(0.0, 5.0)); break;
          case 1: offset = in.ConsumeFloatingPointInRange<double>(1.0, 4e9); break;
          default: t = std::min(60.0, t + in.ConsumeFloatingPointInRange<double>(0.0, 1.0));
        }
        break;
      default: t = std::min(60.0, t + 0.01);
    }
  }
  // Whatever happened, the estimate must not be reported with non-finite numbers.
  Eigen::Vector3d rate;
  Eigen::Matrix3d covariance;
  if (pipeline.lastBodyRate(&rate, &covariance) && !(rate.allFinite() && covariance.allFinite())) std::abort();
  (void)pipeline.rejections();
  (void)pipeline.timeJumpResets();
  return 0;
}
