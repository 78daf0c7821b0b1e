#include "beacon_landing/sim/ir_renderer.hpp"

#include <algorithm>
#include <cmath>

#include "beacon_landing/core/fast_random.hpp"

namespace beacon_landing {
namespace sim {

namespace {

constexpr int kTextureLog2Size = 10;        // 1024 texels ...
constexpr double kTexelM = 0.5;             // ... of 0.5 m: a 512 m tile
constexpr float kRunwayTextureScale = 0.3f; // pavement is more uniform than fields
constexpr float kSkyGradientScale = 3.0f;   // zenith level reached at sin(elevation) = 1/3
constexpr int kHazeTableSize = 4096;
constexpr double kHazeTableRangeVisibilities = 8.0;
constexpr int kNormalTableBits = 16;
constexpr double kPsfExtentSigmas = 4.0;    // splat window half-width
constexpr double kGlarePeak = 3.0;          // sun glare at the sun's pixel, full scales
constexpr double kGlareFalloffDiagonals = 0.5;
constexpr double kMinSourceDepthM = 0.5;

std::uint32_t xorshift32(std::uint32_t* state) {
  std::uint32_t x = *state;
  x ^= x << 13;
  x ^= x >> 17;
  x ^= x << 5;
  return *state = x;
}

}  // namespace

IrRenderer::IrRenderer(const CameraModel& camera, const CameraConfig& config, const SceneConfig& scene,
                       const SiteConfig& site, std::uint64_t seed)
    : camera_(camera),
      config_(config),
      scene_(scene),
      site_(site),
      texture_(kTextureLog2Size, kTexelM, seed * 7919 + static_cast<std::uint64_t>(scene.seed_offset)),
      exposure_(config.exposure),
      max_dn_(config.bits == 8 ? 255 : 4095),
      width_(camera.width()),
      height_(camera.height()) {
  const size_t n = static_cast<size_t>(width_) * height_;
  const Eigen::Matrix3d k_inverse = camera_.K().inverse();
  rays_.resize(3 * n);
  for (int v = 0; v < height_; ++v) {
    for (int u = 0; u < width_; ++u) {
      const Eigen::Vector2d ideal = camera_.pixelToIdeal(Eigen::Vector2d(u, v));
      const Eigen::Vector3d ray = (k_inverse * Eigen::Vector3d(ideal.x(), ideal.y(), 1.0)).normalized();
      const size_t i = static_cast<size_t>(v) * width_ + u;
      for (int c = 0; c < 3; ++c) rays_[3 * i + c] = static_cast<float>(ray[c]);
    }
  }
  ray_angle_.resize(n);
  for (int v = 0; v < height_; ++v) {
    for (int u = 0; u < width_; ++u) {
      const size_t i = static_cast<size_t>(v) * width_ + u;
      const size_t neighbour = u + 1 < width_ ? i + 1 : i - 1;
      const Eigen::Map<const Eigen::Vector3f> a(&rays_[3 * i]), b(&rays_[3 * neighbour]);
      ray_angle_[i] = (a - b).norm();
    }
  }

  FastRandom random(seed ^ 0xF1ED9A77E2ull);
  gain_.resize(n);
  offset_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    gain_[i] = static_cast<float>(std::max(0.0, 1.0 + config_.fixed_pattern_gain_sigma * random.gaussian()));
    offset_[i] = static_cast<float>(config_.fixed_pattern_offset_sigma * random.gaussian());
  }

  // The sun sits just above the top edge of the image.
  glare_.resize(n);
  const double sun_u = 0.5 * width_, sun_v = -0.2 * height_;
  const double falloff = kGlareFalloffDiagonals * std::hypot(width_, height_);
  for (int v = 0; v < height_; ++v) {
    for (int u = 0; u < width_; ++u) {
      glare_[static_cast<size_t>(v) * width_ + u] =
          static_cast<float>(kGlarePeak * std::exp(-std::hypot(u - sun_u, v - sun_v) / falloff));
    }
  }

  haze_table_.resize(kHazeTableSize);
  const double haze_range = kHazeTableRangeVisibilities * scene_.visibility_m;
  haze_table_step_m_ = static_cast<float>(haze_range / (kHazeTableSize - 1));
  for (int i = 0; i < kHazeTableSize; ++i) {
    haze_table_[i] = static_cast<float>(std::exp(-i * haze_table_step_m_ / scene_.visibility_m));
  }

  normal_table_.resize(1u << kNormalTableBits);
  for (float& value : normal_table_) value = static_cast<float>(random.gaussian());
  noise_state_ = static_cast<std::uint32_t>(seed * 2654435761u) | 1u;

  signal_.resize(n);
  column_spill_.resize(height_);
  column_touched_.resize(width_);
  weights_x_.reserve(256);
  weights_y_.reserve(256);
}

void IrRenderer::renderBackground(const Eigen::Isometry3d& runway_from_camera) {
  const Eigen::Matrix3f r = runway_from_camera.linear().cast<float>();
  const Eigen::Vector3f c = runway_from_camera.translation().cast<float>();
  const float horizon = static_cast<float>(scene_.sky_horizon_level);
  const float zenith_step = static_cast<float>(scene_.sky_zenith_level - scene_.sky_horizon_level);
  const float ground = static_cast<float>(scene_.ground_level);
  const float runway = static_cast<float>(scene_.runway_level);
  const float contrast = static_cast<float>(scene_.ground_texture_contrast);
  const float half_width = static_cast<float>(0.5 * site_.runway_width_m);
  const float runway_start = static_cast<float>(site_.runway_start_x_m);
  const float runway_end = static_cast<float>(site_.runway_end_x_m);
  const float exposure = static_cast<float>(exposure_);
  const float inv_haze_step = 1.0f / haze_table_step_m_;
  const size_t n = signal_.size();
  for (size_t i = 0; i < n; ++i) {
    const float dx = rays_[3 * i], dy = rays_[3 * i + 1], dz = rays_[3 * i + 2];
    const float wz = r(2, 0) * dx + r(2, 1) * dy + r(2, 2) * dz;
    float level;
    if (wz >= -1e-5f) {
      level = horizon + zenith_step * std::min(1.0f, wz * kSkyGradientScale);
    } else {
      const float range = -c.z() / wz;  // rays are unit vectors: the parameter is the range
      const float gx = c.x() + range * (r(0, 0) * dx + r(0, 1) * dy + r(0, 2) * dz);
      const float gy = c.y() + range * (r(1, 0) * dx + r(1, 1) * dy + r(1, 2) * dz);
      // The footprint is stretched by the grazing angle; the geometric mean of its axes is used.
      const float footprint = range * ray_angle_[i] / std::sqrt(-wz);
      const float texture = texture_.sample(gx, gy, footprint);
      const bool on_runway = std::abs(gy) < half_width && gx > runway_start && gx < runway_end;
      const float surface = on_runway ? runway * (1.0f + kRunwayTextureScale * contrast * texture)
                                      : ground * (1.0f + contrast * texture);
      const size_t haze_index = static_cast<size_t>(range * inv_haze_step);
      const float transmission = haze_index < haze_table_.size() ? haze_table_[haze_index] : 0.0f;
      level = horizon + (std::max(0.0f, surface) - horizon) * transmission;
    }
    signal_[i] = level * exposure * gain_[i];
  }
}

void IrRenderer::splat(const Eigen::Vector2d& pixel, double sigma_px, double total_signal) {
  const double reach = std::ceil(kPsfExtentSigmas * sigma_px) + 1.0;
  const int x0 = std::max(0, static_cast<int>(std::floor(pixel.x() - reach)));
  const int x1 = std::min(width_ - 1, static_cast<int>(std::ceil(pixel.x() + reach)));
  const int y0 = std::max(0, static_cast<int>(std::floor(pixel.y() - reach)));
  const int y1 = std::min(height_ - 1, static_cast<int>(std::ceil(pixel.y() + reach)));
  if (x0 > x1 || y0 > y1 || !(total_signal > 0.0)) return;
  // Pixel i covers [i - 0.5, i + 0.5]: the PSF's integral over it is a difference of erfs.
  const double scale = 1.0 / (std::sqrt(2.0) * sigma_px);
  auto pixelWeights = [&](int first, int last, double centre, std::vector<double>* weights) {
    weights->resize(static_cast<size_t>(last - first + 1));
    double lower = std::erf((first - 0.5 - centre) * scale);
    for (int i = first; i <= last; ++i) {
      const double upper = std::erf((i + 0.5 - centre) * scale);
      (*weights)[i - first] = 0.5 * (upper - lower);
      lower = upper;
    }
  };
  pixelWeights(x0, x1, pixel.x(), &weights_x_);
  pixelWeights(y0, y1, pixel.y(), &weights_y_);
  float peak = 0.0f;
  for (int y = y0; y <= y1; ++y) {
    const double row_signal = total_signal * weights_y_[y - y0];
    const size_t row = static_cast<size_t>(y) * width_;
    for (int x = x0; x <= x1; ++x) {
      float& value = signal_[row + x];
      value += static_cast<float>(row_signal * weights_x_[x - x0]) * gain_[row + x];
      peak = std::max(peak, value);
    }
  }
  if (peak > 1.0f) std::fill(column_touched_.begin() + x0, column_touched_.begin() + x1 + 1, 1);
}

void IrRenderer::bloomColumn(int column) {
  // A fraction of the charge beyond the full well (1.0) spills to both sides along the column
  // and fills neighbours up to the full well before moving on; anti-blooming drains the rest.
  const float spill_share = static_cast<float>(0.5 * config_.blooming_fraction);
  bool any = false;
  for (int y = 0; y < height_; ++y) {
    float& value = signal_[static_cast<size_t>(y) * width_ + column];
    const float excess = value - 1.0f;
    column_spill_[y] = excess > 0.0f ? excess * spill_share : 0.0f;
    if (excess > 0.0f) {
      value = 1.0f;
      any = true;
    }
  }
  if (!any || spill_share == 0.0f) return;
  auto flow = [&](int start, int end, int direction) {
    float carried = 0.0f;
    for (int y = start; y != end; y += direction) {
      float& value = signal_[static_cast<size_t>(y) * width_ + column];
      const float taken = std::min(carried, 1.0f - value);
      value += taken;
      carried += column_spill_[y] - taken;
    }
  };
  flow(0, height_, 1);
  flow(height_ - 1, -1, -1);
}

template <typename Pixel>
void IrRenderer::digitise(cv::Mat* image) {
  const float inv_full_well = static_cast<float>(1.0 / config_.full_well_electrons);
  const float read_noise = static_cast<float>(config_.read_noise);
  const float max_dn = static_cast<float>(max_dn_);
  const std::uint32_t mask = (1u << kNormalTableBits) - 1;
  for (int v = 0; v < height_; ++v) {
    Pixel* out = image->ptr<Pixel>(v);
    const size_t row = static_cast<size_t>(v) * width_;
    for (int u = 0; u < width_; ++u) {
      const float charge = std::min(1.0f, signal_[row + u]);
      const std::uint32_t bits = xorshift32(&noise_state_);
      const float shot = std::sqrt(charge * inv_full_well) * normal_table_[bits & mask];
      const float read = read_noise * normal_table_[bits >> kNormalTableBits];
      const float dn = (charge + shot + read + offset_[row + u]) * max_dn + 0.5f;
      out[u] = static_cast<Pixel>(std::min(max_dn, std::max(0.0f, dn)));
    }
  }
}

void IrRenderer::render(const FrameContent& content, cv::Mat* image) {
  const int type = config_.bits == 8 ? CV_8UC1 : CV_16UC1;
  image->create(height_, width_, type);
  std::fill(column_touched_.begin(), column_touched_.end(), 0);
  if (content.lens_covered) {
    std::fill(signal_.begin(), signal_.end(), 0.0f);
  } else {
    renderBackground(content.runway_from_camera);
    const Eigen::Isometry3d camera_from_runway = content.runway_from_camera.inverse();
    const double psf_variance = config_.psf_sigma_px * config_.psf_sigma_px;
    if (content.sources) {
      for (const PointSource& source : *content.sources) {
        const Eigen::Vector3d p = camera_from_runway * source.position;
        if (p.z() < kMinSourceDepthM) continue;
        // A strong lens folds points far outside the field of view back into the image.
        const Eigen::Vector3d ideal = camera_.K() * (p / p.z());
        if (camera_.hasDistortion() && !camera_.idealIsInImage(ideal.x(), ideal.y())) continue;
        const double range = p.norm();
        const double total = config_.responsivity * source.power_w / (range * range) *
                             std::exp(-range / scene_.visibility_m) * exposure_;
        // Close up the emitter's disc outgrows the PSF; a disc of radius a has variance a^2 / 4.
        const double disc_radius_px = 0.5 * camera_.fx() * source.diameter_m / p.z();
        const double sigma = std::sqrt(psf_variance + 0.25 * disc_radius_px * disc_radius_px);
        splat(camera_.projectToPixel(p), sigma, total);
      }
    }
    if (content.spots) {
      for (const ImageSpot& spot : *content.spots) splat(spot.pixel, config_.psf_sigma_px, spot.signal * exposure_);
    }
    if (content.blinding) {
      const float exposure = static_cast<float>(exposure_);
      for (size_t i = 0; i < signal_.size(); ++i) signal_[i] += glare_[i] * exposure * gain_[i];
      std::fill(column_touched_.begin(), column_touched_.end(), 1);
    }
  }
  for (int column = 0; column < width_; ++column) {
    if (column_touched_[column]) bloomColumn(column);
  }
  if (type == CV_8UC1) {
    digitise<std::uint8_t>(image);
  } else {
    digitise<std::uint16_t>(image);
  }
}

}  // namespace sim
}  // namespace beacon_landing
