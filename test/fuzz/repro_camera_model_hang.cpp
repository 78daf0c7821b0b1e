// Reproducer found while fuzzing (issue 6), kept for the lead: CameraModel::create on a
// plausible barrel lens (plumb_bob k1 = -0.5, fx = fy = 500, 640 x 480) does not return for
// minutes. The image corners lie beyond the radius where x (1 + k1 r^2) peaks, so
// undistortNormalized diverges there, buildVisibilityGrid's bounding box becomes
// ~ -115000 px wide (grid 32847 x 6533 = 214 M cells, 214 MB) and every cell runs two
// Gauss-Newton inversions. With larger coefficients the box is non-finite or beyond int and
// the casts to grid_cols_/grid_rows_ are undefined behaviour. Reached from any camera_info
// (cameraModelFromInfo -> CameraModel::create), i.e. in the nodelet's image callback.
// Build: clang++-14 -std=c++17 -O1 -g -fsanitize=address,undefined -Iinclude -isystem /usr/include/eigen3 \
//          test/fuzz/repro_camera_model_hang.cpp src/core/camera_model.cpp -o /tmp/repro && timeout 30 /tmp/repro
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "beacon_landing/core/camera_model.hpp"

using namespace beacon_landing;

int main(int argc, char** argv) {
  const double k1 = argc > 1 ? std::atof(argv[1]) : -0.5;
  Eigen::Matrix3d k = Eigen::Matrix3d::Identity();
  k(0, 0) = k(1, 1) = 500.0;
  k(0, 2) = 320.0;
  k(1, 2) = 240.0;
  CameraModel camera;
  std::string error;
  const auto start = std::chrono::steady_clock::now();
  const bool ok = CameraModel::create(640, 480, k, DistortionModel::kPlumbBob, {k1, 0, 0, 0, 0}, &camera, &error);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("k1=%g create=%d in %.2f s, ideal bounds min (%g, %g) size (%g, %g) %s\n", k1, ok, s,
              camera.idealBoundsMin().x(), camera.idealBoundsMin().y(), camera.idealBoundsSize().x(),
              camera.idealBoundsSize().y(), error.c_str());
  return s < 1.0 ? 0 : 1;
}
