#include "beacon_landing/sim/ground_texture.hpp"

#include "beacon_landing/core/fast_random.hpp"

namespace beacon_landing {
namespace sim {

namespace {

/*! Octaves of value noise: cell size in texels and amplitude. Coarse octaves give fields and
 *  patches tens of metres wide, fine ones the grain that shows motion close to the ground. */
struct Octave {
  int cell;
  float amplitude;
};
constexpr Octave kOctaves[] = {{128, 0.30f}, {32, 0.25f}, {8, 0.2f}, {2, 0.15f}, {1, 0.1f}};

float smoothstep(float s) { return s * s * (3.0f - 2.0f * s); }

}  // namespace

GroundTexture::GroundTexture(int log2_size, double texel_m, std::uint64_t seed)
    : size_(1 << log2_size), max_level_(log2_size), inv_texel_m_(static_cast<float>(1.0 / texel_m)) {
  FastRandom random(seed);
  std::vector<float> base(static_cast<size_t>(size_) * size_, 0.0f);
  for (const Octave& octave : kOctaves) {
    const int cells = std::max(1, size_ / octave.cell);
    std::vector<float> lattice(static_cast<size_t>(cells) * cells);
    for (float& v : lattice) v = static_cast<float>(random.uniform());
    // Periodic lattice (indices wrap), so the tile repeats without seams.
    for (int y = 0; y < size_; ++y) {
      const float fy = static_cast<float>(y) / octave.cell;
      const int y0 = static_cast<int>(fy) % cells, y1 = (y0 + 1) % cells;
      const float sy = smoothstep(fy - std::floor(fy));
      for (int x = 0; x < size_; ++x) {
        const float fx = static_cast<float>(x) / octave.cell;
        const int x0 = static_cast<int>(fx) % cells, x1 = (x0 + 1) % cells;
        const float sx = smoothstep(fx - std::floor(fx));
        const float top = lattice[y0 * cells + x0] * (1 - sx) + lattice[y0 * cells + x1] * sx;
        const float bottom = lattice[y1 * cells + x0] * (1 - sx) + lattice[y1 * cells + x1] * sx;
        base[static_cast<size_t>(y) * size_ + x] += octave.amplitude * (top * (1 - sy) + bottom * sy);
      }
    }
  }
  double sum = 0.0, sum_squares = 0.0;
  for (float v : base) {
    sum += v;
    sum_squares += static_cast<double>(v) * v;
  }
  const double mean = sum / base.size();
  const double rms = std::sqrt(std::max(1e-12, sum_squares / base.size() - mean * mean));
  for (float& v : base) v = static_cast<float>((v - mean) / rms);
  levels_.push_back(std::move(base));
  for (int level = 1; level <= max_level_; ++level) {
    const std::vector<float>& fine = levels_.back();
    const int fine_size = size_ >> (level - 1), size = fine_size / 2;
    std::vector<float> coarse(static_cast<size_t>(size) * size);
    for (int y = 0; y < size; ++y) {
      for (int x = 0; x < size; ++x) {
        const size_t i = static_cast<size_t>(2 * y) * fine_size + 2 * x;
        coarse[static_cast<size_t>(y) * size + x] =
            0.25f * (fine[i] + fine[i + 1] + fine[i + fine_size] + fine[i + fine_size + 1]);
      }
    }
    levels_.push_back(std::move(coarse));
  }
  for (int level = 0; level <= max_level_; ++level) level_scale_.push_back(1.0f / static_cast<float>(1 << level));
}

}  // namespace sim
}  // namespace beacon_landing
