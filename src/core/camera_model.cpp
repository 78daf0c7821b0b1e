#include "beacon_landing/core/camera_model.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace beacon_landing {

namespace {
// Cell of the ideal-pixel visibility grid; at 4 px the grid is exact to well under one
// beacon spacing and costs ~100 kB for a megapixel camera.
constexpr double kVisibilityCellPx = 4.0;
// Normalised radius (tan of the angle off axis, squared) past which no lens model is trusted:
// 10 is 84 degrees off axis.
constexpr double kMaxNormalizedRadiusSq = 100.0;
// A border pixel whose undistortion does not map back within this is past the fold of the
// distortion polynomial and is left out of the ideal image's extent.
constexpr double kRoundTripTolerancePx = 0.01;
// The ideal image is kept within this many image sizes of the principal point.
constexpr double kMaxIdealExtent = 2.0;
// Largest image accepted: a camera_info claiming more (the fuzzer sent 43 Mpx) is refused
// rather than letting the detector reserve gigabytes.
constexpr long long kMaxImagePixels = 4096LL * 4096LL;
}  // namespace

bool parseDistortionModel(const std::string& name, DistortionModel* model) {
  if (name.empty() || name == "none") {
    *model = DistortionModel::kNone;
  } else if (name == "plumb_bob") {
    *model = DistortionModel::kPlumbBob;
  } else if (name == "rational_polynomial") {
    *model = DistortionModel::kRationalPolynomial;
  } else {
    return false;
  }
  return true;
}

bool CameraModel::create(int width, int height, const Eigen::Matrix3d& k, DistortionModel model,
                         const std::vector<double>& d, CameraModel* camera, std::string* error) {
  if (width <= 0 || height <= 0) {
    *error = "image size " + std::to_string(width) + "x" + std::to_string(height) + " is not positive";
    return false;
  }
  if (static_cast<long long>(width) * height > kMaxImagePixels) {
    *error = "image size " + std::to_string(width) + "x" + std::to_string(height) +
             " is larger than 4096x4096 pixels (the detector's buffers would take gigabytes)";
    return false;
  }
  if (!k.allFinite() || !(k(0, 0) > 0.0) || !(k(1, 1) > 0.0)) {
    *error = "K has a non-positive or non-finite focal length (uncalibrated camera?)";
    return false;
  }
  if (k(2, 2) != 1.0 || k(1, 0) != 0.0 || k(2, 0) != 0.0 || k(2, 1) != 0.0) {
    *error = "K is not an upper-triangular intrinsic matrix with K[8] = 1";
    return false;
  }
  if (std::abs(k(0, 2) - 0.5 * width) > width || std::abs(k(1, 2) - 0.5 * height) > height) {
    *error = "K's principal point lies far outside the image";
    return false;
  }
  for (double v : d) {
    if (!std::isfinite(v)) {
      *error = "D has a non-finite coefficient";
      return false;
    }
  }
  const bool all_zero = std::all_of(d.begin(), d.end(), [](double v) { return v == 0.0; });
  if (model == DistortionModel::kPlumbBob && d.size() != 5 && !(d.empty())) {
    *error = "plumb_bob needs 5 coefficients in D, got " + std::to_string(d.size());
    return false;
  }
  if (model == DistortionModel::kRationalPolynomial && d.size() != 8 && !(d.empty())) {
    *error = "rational_polynomial needs 8 coefficients in D, got " + std::to_string(d.size());
    return false;
  }
  if (model == DistortionModel::kNone && !all_zero) {
    *error = "D has non-zero coefficients but no distortion model";
    return false;
  }

  CameraModel c;
  c.width_ = width;
  c.height_ = height;
  c.k_ = k;
  c.k_inv_ = k.inverse();
  c.d_ = d;
  c.model_ = all_zero ? DistortionModel::kNone : model;
  auto coeff = [&d](size_t i) { return i < d.size() ? d[i] : 0.0; };
  c.k1_ = coeff(0);
  c.k2_ = coeff(1);
  c.p1_ = coeff(2);
  c.p2_ = coeff(3);
  c.k3_ = coeff(4);
  c.k4_ = coeff(5);
  c.k5_ = coeff(6);
  c.k6_ = coeff(7);
  c.buildVisibilityGrid();
  *camera = std::move(c);
  return true;
}

Eigen::Vector2d CameraModel::distortNormalized(const Eigen::Vector2d& p) const {
  if (model_ == DistortionModel::kNone) return p;
  const double x = p.x(), y = p.y();
  const double r2 = x * x + y * y;
  const double r4 = r2 * r2, r6 = r4 * r2;
  const double radial =
      (1.0 + k1_ * r2 + k2_ * r4 + k3_ * r6) / (1.0 + k4_ * r2 + k5_ * r4 + k6_ * r6);
  return {x * radial + 2.0 * p1_ * x * y + p2_ * (r2 + 2.0 * x * x),
          y * radial + p1_ * (r2 + 2.0 * y * y) + 2.0 * p2_ * x * y};
}

Eigen::Vector2d CameraModel::undistortNormalized(const Eigen::Vector2d& distorted) const {
  if (model_ == DistortionModel::kNone) return distorted;
  Eigen::Vector2d x = distorted;
  // Gauss-Newton with a numeric Jacobian: a handful of iterations converge to machine precision
  // for any lens a calibration tool accepts, unlike OpenCV's fixed-point iteration at the corners.
  constexpr double kStep = 1e-7;
  for (int iter = 0; iter < 20; ++iter) {
    const Eigen::Vector2d f = distortNormalized(x) - distorted;
    if (f.squaredNorm() < 1e-24) break;
    // Beyond the radius where the polynomial folds back there is no inverse; stop before the
    // iteration runs off (callers check the round trip).
    if (!(x.squaredNorm() < kMaxNormalizedRadiusSq)) break;
    Eigen::Matrix2d j;
    j.col(0) = (distortNormalized(x + Eigen::Vector2d(kStep, 0.0)) - distortNormalized(x)) / kStep;
    j.col(1) = (distortNormalized(x + Eigen::Vector2d(0.0, kStep)) - distortNormalized(x)) / kStep;
    const double det = j.determinant();
    if (std::abs(det) < 1e-12) break;
    x -= j.inverse() * f;
  }
  return x;
}

Eigen::Vector2d CameraModel::projectToPixel(const Eigen::Vector3d& point_camera) const {
  const Eigen::Vector2d d = distortNormalized(point_camera.head<2>() / point_camera.z());
  return {fx() * d.x() + k_(0, 1) * d.y() + cx(), fy() * d.y() + cy()};
}

Eigen::Vector2d CameraModel::pixelToIdeal(const Eigen::Vector2d& pixel) const {
  if (model_ == DistortionModel::kNone) return pixel;
  const Eigen::Vector3d n = k_inv_ * Eigen::Vector3d(pixel.x(), pixel.y(), 1.0);
  const Eigen::Vector2d u = undistortNormalized(n.head<2>());
  return (k_ * Eigen::Vector3d(u.x(), u.y(), 1.0)).head<2>();
}

Eigen::Vector2d CameraModel::idealToPixel(const Eigen::Vector2d& ideal) const {
  if (model_ == DistortionModel::kNone) return ideal;
  const Eigen::Vector3d n = k_inv_ * Eigen::Vector3d(ideal.x(), ideal.y(), 1.0);
  return projectToPixel(Eigen::Vector3d(n.x(), n.y(), 1.0));
}

void CameraModel::buildVisibilityGrid() {
  // The ideal image of the sensor is the undistorted image border; sample it for a bounding box.
  double u_min = 0.0, v_min = 0.0, u_max = width_, v_max = height_;
  if (model_ != DistortionModel::kNone) {
    u_min = v_min = 1e300;
    u_max = v_max = -1e300;
    constexpr int kSamples = 64;
    for (int i = 0; i <= kSamples; ++i) {
      const double s = static_cast<double>(i) / kSamples;
      const Eigen::Vector2d border[4] = {{s * width_, 0.0},
                                         {s * width_, double(height_)},
                                         {0.0, s * height_},
                                         {double(width_), s * height_}};
      for (const auto& b : border) {
        const Eigen::Vector2d ideal = pixelToIdeal(b);
        if (!ideal.allFinite() || (idealToPixel(ideal) - b).norm() > kRoundTripTolerancePx) continue;
        u_min = std::min(u_min, ideal.x());
        u_max = std::max(u_max, ideal.x());
        v_min = std::min(v_min, ideal.y());
        v_max = std::max(v_max, ideal.y());
      }
    }
  }
  // Past the fold an ideal image can reach far out; beacons there are not worth a grid cell.
  u_min = std::max(u_min, cx() - kMaxIdealExtent * width_);
  u_max = std::min(u_max, cx() + kMaxIdealExtent * width_);
  v_min = std::max(v_min, cy() - kMaxIdealExtent * height_);
  v_max = std::min(v_max, cy() + kMaxIdealExtent * height_);
  if (!(u_min < u_max && v_min < v_max)) {  // no border pixel inverts: keep the raw image
    u_min = v_min = 0.0;
    u_max = width_;
    v_max = height_;
  }
  grid_origin_u_ = u_min;
  grid_origin_v_ = v_min;
  inv_grid_cell_ = 1.0 / kVisibilityCellPx;
  grid_cols_ = static_cast<int>(std::ceil((u_max - u_min) / kVisibilityCellPx)) + 1;
  grid_rows_ = static_cast<int>(std::ceil((v_max - v_min) / kVisibilityCellPx)) + 1;
  inside_grid_.assign(static_cast<size_t>(grid_cols_) * grid_rows_, 0);
  for (int gy = 0; gy < grid_rows_; ++gy) {
    for (int gx = 0; gx < grid_cols_; ++gx) {
      const Eigen::Vector2d ideal(u_min + (gx + 0.5) * kVisibilityCellPx,
                                  v_min + (gy + 0.5) * kVisibilityCellPx);
      const Eigen::Vector2d pixel = idealToPixel(ideal);
      const bool inside = pixel.x() >= 0.0 && pixel.y() >= 0.0 && pixel.x() < width_ &&
                          pixel.y() < height_ &&
                          // Strong distortion polynomials fold back far outside the field of
                          // view; such ideal points must not count as seen.
                          (pixelToIdeal(pixel) - ideal).norm() < 0.5;
      inside_grid_[static_cast<size_t>(gy) * grid_cols_ + gx] = inside ? 1 : 0;
    }
  }
  inner_ = innerRectangle();
}

CameraModel::CellRectangle CameraModel::innerRectangle() const {
  // Grown from the centre cell, one side at a time, while the new column or row is in the image
  // throughout. Not the largest such rectangle in general, but near it for a lens's convex field.
  auto all_inside = [&](const CellRectangle& cells) {
    for (int row = cells.first_row; row < cells.end_row; ++row)
      for (int col = cells.first_col; col < cells.end_col; ++col)
        if (inside_grid_[static_cast<size_t>(row) * grid_cols_ + col] == 0) return false;
    return true;
  };
  const int col = grid_cols_ / 2, row = grid_rows_ / 2;
  CellRectangle r{col, col + 1, row, row + 1};
  if (!all_inside(r)) return CellRectangle{};
  bool grown = true;
  while (grown) {
    grown = false;
    // The column or row just outside each side (of the rectangle as grown so far), taken when all
    // of it is in the image.
    for (int k = 0; k < 4; ++k) {
      const CellRectangle side = k == 0   ? CellRectangle{r.first_col - 1, r.first_col, r.first_row, r.end_row}
                                 : k == 1 ? CellRectangle{r.end_col, r.end_col + 1, r.first_row, r.end_row}
                                 : k == 2 ? CellRectangle{r.first_col, r.end_col, r.first_row - 1, r.first_row}
                                          : CellRectangle{r.first_col, r.end_col, r.end_row, r.end_row + 1};
      const bool on_grid = side.first_col >= 0 && side.end_col <= grid_cols_ && side.first_row >= 0 &&
                           side.end_row <= grid_rows_;
      if (!on_grid || !all_inside(side)) continue;
      r = {std::min(r.first_col, side.first_col), std::max(r.end_col, side.end_col),
           std::min(r.first_row, side.first_row), std::max(r.end_row, side.end_row)};
      grown = true;
    }
  }
  return r;
}

}  // namespace beacon_landing
