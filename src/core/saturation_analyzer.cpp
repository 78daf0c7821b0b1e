#include "beacon_landing/core/saturation_analyzer.hpp"

#include <algorithm>
#include <cmath>

namespace beacon_landing {

namespace {

// A light's centroid can sit off its saturated core (an asymmetric bloom, a clipped edge):
// the core is looked for this far around it.
constexpr int kSeedSearchRadiusPx = 2;

}  // namespace

SaturationAnalyzer::SaturationAnalyzer(int max_component_px) : max_component_px_(std::max(1, max_component_px)) {}

ExposureObservation SaturationAnalyzer::analyze(const GreyImageView& image, const std::vector<Detection>& detections,
                                                int significant_bits) {
  ExposureObservation observation;
  if (image.data == nullptr || image.width <= 0 || image.height <= 0) return observation;
  observation.valid = true;
  observation.lights = static_cast<int>(detections.size());
  for (const Detection& d : detections) {
    observation.brightest_peak = std::max(observation.brightest_peak, static_cast<double>(d.peak));
  }
  const size_t pixels = static_cast<size_t>(image.width) * image.height;
  if (visited_.size() < pixels) visited_.assign(pixels, 0);
  if (image.bits_per_pixel == 16) {
    const int bits = significant_bits > 0 && significant_bits < 16 ? significant_bits : 16;
    analyzeTyped<std::uint16_t>(image, detections, (1u << bits) - 1u, &observation);
  } else {
    analyzeTyped<std::uint8_t>(image, detections, 255u, &observation);
  }
  for (int index : touched_) visited_[static_cast<size_t>(index)] = 0;
  touched_.clear();
  return observation;
}

template <typename Pixel>
void SaturationAnalyzer::analyzeTyped(const GreyImageView& image, const std::vector<Detection>& detections,
                                      unsigned saturated_value, ExposureObservation* observation) {
  const int w = image.width, h = image.height;
  auto saturatedAt = [&](int x, int y) {
    const Pixel* row = reinterpret_cast<const Pixel*>(image.data + static_cast<size_t>(y) * image.step);
    return static_cast<unsigned>(row[x]) >= saturated_value;
  };
  for (const Detection& d : detections) {
    if (!d.saturated || !std::isfinite(d.u) || !std::isfinite(d.v)) continue;
    const int cu = static_cast<int>(std::lround(std::clamp(d.u, 0.0, w - 1.0)));
    const int cv = static_cast<int>(std::lround(std::clamp(d.v, 0.0, h - 1.0)));
    int seed = -1;
    for (int dy = -kSeedSearchRadiusPx; dy <= kSeedSearchRadiusPx && seed < 0; ++dy) {
      for (int dx = -kSeedSearchRadiusPx; dx <= kSeedSearchRadiusPx; ++dx) {
        const int x = cu + dx, y = cv + dy;
        if (x < 0 || y < 0 || x >= w || y >= h || !saturatedAt(x, y)) continue;
        seed = y * w + x;
        break;
      }
    }
    // No core near the centroid, or a core an earlier light already measured (one component).
    if (seed < 0 || visited_[static_cast<size_t>(seed)]) continue;
    int area = 0;
    stack_.clear();
    stack_.push_back(seed);
    visited_[static_cast<size_t>(seed)] = 1;
    touched_.push_back(seed);
    auto visit = [&](int x, int y) {
      const int index = y * w + x;
      if (visited_[static_cast<size_t>(index)] || !saturatedAt(x, y)) return;
      visited_[static_cast<size_t>(index)] = 1;
      touched_.push_back(index);
      stack_.push_back(index);
    };
    while (!stack_.empty() && area < max_component_px_) {
      const int index = stack_.back();
      stack_.pop_back();
      ++area;
      const int y = index / w, x = index - y * w;
      if (x > 0) visit(x - 1, y);
      if (x + 1 < w) visit(x + 1, y);
      if (y > 0) visit(x, y - 1);
      if (y + 1 < h) visit(x, y + 1);
    }
    ++observation->saturated_lights;
    observation->saturated_pixels += area;
    observation->largest_saturated_blob_px = std::max(observation->largest_saturated_blob_px, area);
  }
}

}  // namespace beacon_landing
