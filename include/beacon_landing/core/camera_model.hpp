#pragma once
/*! \file camera_model.hpp
 *  Pinhole camera with the two distortion models of sensor_msgs/CameraInfo that matter for
 *  narrow-band IR cameras: plumb_bob (k1 k2 p1 p2 k3) and rational_polynomial
 *  (k1 k2 p1 p2 k3 k4 k5 k6). The estimator works in "ideal" pixels, the pixels a distortion-free
 *  camera with the same K would see, so that projection is a plain homography: detections are
 *  undistorted once per frame instead of distorting every particle's projections.
 */

#include <Eigen/Core>
#include <string>
#include <vector>

namespace beacon_landing {

enum class DistortionModel { kNone, kPlumbBob, kRationalPolynomial };

/*! Parses a CameraInfo distortion model name ("plumb_bob", "rational_polynomial", "" or "none").
 *  Returns false for an unknown name. */
bool parseDistortionModel(const std::string& name, DistortionModel* model);

class CameraModel {
 public:
  CameraModel() = default;

  /*! Builds a camera; returns false and sets \p error (naming the offending field) when the
   *  intrinsics cannot describe a real camera: non-positive size or focal length, a principal
   *  point far outside the image, a distortion vector of the wrong length or with non-finite values. */
  static bool create(int width, int height, const Eigen::Matrix3d& k, DistortionModel model,
                     const std::vector<double>& d, CameraModel* camera, std::string* error);

  int width() const { return width_; }
  int height() const { return height_; }
  const Eigen::Matrix3d& K() const { return k_; }
  double fx() const { return k_(0, 0); }
  double fy() const { return k_(1, 1); }
  double cx() const { return k_(0, 2); }
  double cy() const { return k_(1, 2); }
  DistortionModel distortionModel() const { return model_; }
  const std::vector<double>& distortion() const { return d_; }
  bool hasDistortion() const { return model_ != DistortionModel::kNone; }

  /*! Applies the lens distortion to normalised image coordinates (x/z, y/z). */
  Eigen::Vector2d distortNormalized(const Eigen::Vector2d& undistorted) const;
  /*! Inverts distortNormalized by Gauss-Newton; exact to 1e-10 inside the field of view. */
  Eigen::Vector2d undistortNormalized(const Eigen::Vector2d& distorted) const;

  /*! Full projection of a point in the camera optical frame to a raw (distorted) pixel.
   *  The caller makes sure z > 0. */
  Eigen::Vector2d projectToPixel(const Eigen::Vector3d& point_camera) const;

  /*! Raw pixel -> ideal pixel, and back. */
  Eigen::Vector2d pixelToIdeal(const Eigen::Vector2d& pixel) const;
  Eigen::Vector2d idealToPixel(const Eigen::Vector2d& ideal) const;

  /*! Bounding box of the ideal pixels the sensor sees (the undistorted image border). */
  Eigen::Vector2d idealBoundsMin() const { return {grid_origin_u_, grid_origin_v_}; }
  Eigen::Vector2d idealBoundsSize() const { return Eigen::Vector2d(grid_cols_, grid_rows_) / inv_grid_cell_; }

  /*! True when an ideal pixel is seen by the real sensor (maps inside the raw image). Uses a
   *  lookup grid built once in create(), so it costs a few instructions per call. */
  bool idealIsInImage(double u, double v) const {
    const double gx = (u - grid_origin_u_) * inv_grid_cell_;
    const double gy = (v - grid_origin_v_) * inv_grid_cell_;
    // Compared before the cast: converting a double beyond int's range is undefined (the
    // fuzzer found 1e307), and NaN fails every comparison.
    if (!(gx >= 0.0 && gy >= 0.0 && gx < grid_cols_ && gy < grid_rows_)) return false;
    return inside_grid_[static_cast<size_t>(gy) * grid_cols_ + static_cast<size_t>(gx)] != 0;
  }

  /*! idealIsInImage()'s grid in plain form (cols * rows bytes, row-major), for vectorised
   *  callers (particle_scoring.hpp). */
  struct VisibilityGrid {
    double origin_u, origin_v, inv_cell;
    int cols, rows;
    const unsigned char* cells;
    /*! A rectangle of cells, [first_col, end_col) x [first_row, end_row), every one of them in
     *  the image: a point in it needs no look-up. Empty when the centre cell is not in the image. */
    int first_col, end_col, first_row, end_row;
  };
  VisibilityGrid visibilityGrid() const {
    return {grid_origin_u_, grid_origin_v_, inv_grid_cell_, grid_cols_, grid_rows_, inside_grid_.data(),
            inner_.first_col, inner_.end_col, inner_.first_row, inner_.end_row};
  }

 private:
  struct CellRectangle {
    int first_col = 0, end_col = 0, first_row = 0, end_row = 0;
  };
  void buildVisibilityGrid();
  CellRectangle innerRectangle() const;

  int width_ = 0;
  int height_ = 0;
  Eigen::Matrix3d k_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d k_inv_ = Eigen::Matrix3d::Identity();
  DistortionModel model_ = DistortionModel::kNone;
  std::vector<double> d_;  // as given, for writing CameraInfo back out
  double k1_ = 0, k2_ = 0, p1_ = 0, p2_ = 0, k3_ = 0, k4_ = 0, k5_ = 0, k6_ = 0;

  double grid_origin_u_ = 0.0;
  double grid_origin_v_ = 0.0;
  double inv_grid_cell_ = 1.0;
  int grid_cols_ = 0;
  int grid_rows_ = 0;
  std::vector<unsigned char> inside_grid_;
  CellRectangle inner_;  // see VisibilityGrid
};

}  // namespace beacon_landing
