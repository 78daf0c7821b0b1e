#pragma once
/*! \file frame_lights.hpp
 *  One frame's detected lights as the estimator's stages read them: where each is (ideal pixels,
 *  in the detector's order, strongest first, which is also the nearest-light field's order), how
 *  big its blob is and how bright it stands above its surroundings.
 */

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace beacon_landing {

struct FrameLights {
  std::vector<Eigen::Vector2d> ideal;  // centroids, ideal pixels
  std::vector<double> radius_px;       // sqrt(area / pi) of the centroid region, raw pixels
  std::vector<double> amplitude;       // peak above the local mean, fraction of full scale
  std::vector<Eigen::Matrix2d> spread;  // the blob's second moments about its centroid, raw px^2

  size_t size() const { return ideal.size(); }

  void clear() {
    ideal.clear();
    radius_px.clear();
    amplitude.clear();
    spread.clear();
  }

  void reserve(size_t n) {
    ideal.reserve(n);
    radius_px.reserve(n);
    amplitude.reserve(n);
    spread.reserve(n);
  }

  void add(const Eigen::Vector2d& ideal_centroid, double blob_radius_px, double blob_amplitude,
           const Eigen::Matrix2d& blob_spread = Eigen::Matrix2d::Zero()) {
    ideal.push_back(ideal_centroid);
    radius_px.push_back(blob_radius_px);
    amplitude.push_back(blob_amplitude);
    spread.push_back(blob_spread);
  }
};

}  // namespace beacon_landing
