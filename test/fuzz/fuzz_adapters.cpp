// libFuzzer harness (issue 6): hostile CameraInfo, Imu, Range, MagneticField, Image and
// initialpose messages straight into the adapters of message_adapters.hpp. Each accepted
// result is checked for the promises the header makes (finite, unit quaternion, in range).
// Build and run: scripts/run_fuzz.sh
#include <cmath>
#include <cstdlib>

#include "beacon_landing/ros/message_adapters.hpp"
#include "fuzz_messages.hpp"

using namespace beacon_landing;

namespace {

const test::SyntheticScene& scene() {
  static const test::SyntheticScene* s = [] {
    RunwayModel runway;
    runway.beacons = {{-300, 0}, {-150, 0}, {0, 15}, {0, -15}, {300, 15}, {300, -15}, {600, 15}, {600, -15}};
    return new test::SyntheticScene(runway, "base_link");
  }();
  return *s;
}

/*! One rendered frame, copied per use: rendering costs more than the adapters themselves. */
const sensor_msgs::Image& sceneImage() {
  static const sensor_msgs::Image* image = new sensor_msgs::Image(scene().image(5.0, ros::Time(1005.0)));
  return *image;
}

Eigen::Quaterniond someRotation(FuzzedDataProvider& in) {
  Eigen::Quaterniond q(in.ConsumeFloatingPointInRange<double>(-1, 1), in.ConsumeFloatingPointInRange<double>(-1, 1),
                       in.ConsumeFloatingPointInRange<double>(-1, 1), in.ConsumeFloatingPointInRange<double>(-1, 1));
  if (q.norm() < 1e-3) return Eigen::Quaterniond::Identity();
  return q.normalized();
}

void check(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  const double t = in.ConsumeFloatingPointInRange<double>(0.0, 30.0);
  const ros::Time stamp(1000.0 + t);
  while (in.remaining_bytes() > 0) {
    switch (in.ConsumeIntegralInRange<int>(0, 5)) {
      case 0: {
        sensor_msgs::Imu msg = scene().imu(t, stamp);
        fuzz::mutate(in, &msg);
        ImuSample sample;
        Eigen::Matrix3d cov;
        if (imuToSample(msg, someRotation(in), &sample, &cov).accepted()) {
          check(sample.orientation_enu_base.coeffs().allFinite());
          check(std::abs(sample.orientation_enu_base.norm() - 1.0) < 1e-6);
          check(sample.angular_velocity_base.allFinite() && cov.allFinite());
          check(std::isfinite(sample.roll_pitch_variance) && sample.roll_pitch_variance >= 0.0);
        }
        break;
      }
      case 1: {
        sensor_msgs::Range msg = scene().altimeter(t, stamp);
        fuzz::mutate(in, &msg);
        Eigen::Isometry3d base_to_sensor = Eigen::Isometry3d::Identity();
        base_to_sensor.linear() = someRotation(in).toRotationMatrix();
        RangeSample sample;
        if (rangeToSample(msg, base_to_sensor, &sample).accepted()) {
          check(std::isfinite(sample.range) && sample.range >= msg.min_range && sample.range <= msg.max_range);
        }
        break;
      }
      case 2: {
        sensor_msgs::MagneticField msg = fuzz::magneticField(in, scene().imu(t, stamp));
        MagneticSample sample;
        if (magneticFieldToSample(msg, someRotation(in), &sample).accepted()) {
          check(sample.field_base.allFinite() && sample.field_base.norm() > 0.0);
        }
        break;
      }
      case 3: {
        sensor_msgs::CameraInfo info = scene().cameraInfo(stamp);
        const sensor_msgs::CameraInfo good = info;
        fuzz::mutate(in, &info);
        CameraModel camera;
        if (cameraModelFromInfo(info, &camera).accepted()) {
          check(camera.width() > 0 && camera.height() > 0);
          const Eigen::Vector2d ideal = camera.pixelToIdeal({camera.width() / 2.0, camera.height() / 2.0});
          (void)camera.idealIsInImage(ideal.x(), ideal.y());
        }
        (void)sameCalibration(info, good);
        break;
      }
      case 4: {
        const sensor_msgs::CameraInfo info = scene().cameraInfo(stamp);
        sensor_msgs::Image image = sceneImage();
        image.header.stamp = stamp;
        fuzz::mutate(in, &image);
        cv::Mat buffer;
        GreyImageView view;
        int expected_w = static_cast<int>(info.width), expected_h = static_cast<int>(info.height);
        if (in.ConsumeBool()) {  // camera_info agreeing with whatever the image claims
          expected_w = static_cast<int>(image.width);
          expected_h = static_cast<int>(image.height);
        }
        if (greyViewFromImage(image, expected_w, expected_h, &buffer, &view).accepted()) {
          check(view.data != nullptr && view.width == expected_w && view.height == expected_h);
          check(view.bits_per_pixel == 8 || view.bits_per_pixel == 16);
          // Touch the last byte of the view: ASan catches a view larger than its storage.
          const std::size_t last = view.step * (view.height - 1) + view.width * (view.bits_per_pixel / 8) - 1;
          volatile std::uint8_t sink = view.data[last];
          (void)sink;
        }
        break;
      }
      default: {
        geometry_msgs::PoseWithCovarianceStamped msg;
        msg.header.stamp = stamp;
        msg.header.frame_id = "runway";
        msg.pose.pose.position.x = -800;
        msg.pose.pose.position.z = 40;
        msg.pose.pose.orientation.w = 1.0;
        msg.pose.covariance[0] = msg.pose.covariance[7] = msg.pose.covariance[14] = 4.0;
        msg.pose.covariance[35] = 0.01;
        fuzz::mutate(in, &msg);
        ReseedRequest request;
        if (initialPoseToReseed(msg, "runway", &request).accepted()) {
          check(request.position.allFinite() && std::isfinite(request.yaw_rad) && request.sigma.allFinite());
          check((request.sigma.array() > 0.0).all());
        }
      }
    }
  }
  return 0;
}
