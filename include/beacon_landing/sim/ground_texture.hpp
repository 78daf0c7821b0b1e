#pragma once
/*! \file ground_texture.hpp
 *  A tiled procedural ground texture fixed to the runway plane: multi-octave periodic value
 *  noise with a box-filtered mip pyramid, so that far-away ground is averaged instead of aliased.
 */

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace beacon_landing {
namespace sim {

class GroundTexture {
 public:
  GroundTexture() = default;
  /*! A tile of 2^log2_size texels, \p texel_m metres each, values with zero mean and unit RMS. */
  GroundTexture(int log2_size, double texel_m, std::uint64_t seed);

  /*! Value at ground point (x, y) for a pixel footprint of \p footprint_m metres: nearest texel
   *  of the mip level whose texels are about the footprint's size, or bilinear between the
   *  finest texels where a texel covers several pixels (close to the ground). */
  float sample(float x, float y, float footprint_m) const {
    const float texels = footprint_m * inv_texel_m_;
    if (texels <= 1.0f) return bilinear(x * inv_texel_m_ - 0.5f, y * inv_texel_m_ - 0.5f);
    const int level = std::min(max_level_, binaryExponent(texels) + 1);
    const float scale = inv_texel_m_ * level_scale_[level];
    const int mask = (size_ >> level) - 1;
    const int ix = floorToInt(x * scale) & mask;
    const int iy = floorToInt(y * scale) & mask;
    return levels_[level][static_cast<size_t>(iy) * (mask + 1) + ix];
  }

 private:
  float bilinear(float u, float v) const {
    const int u0 = floorToInt(u), v0 = floorToInt(v);
    const float su = u - static_cast<float>(u0), sv = v - static_cast<float>(v0);
    const int mask = size_ - 1;
    const std::vector<float>& t = levels_[0];
    const size_t row0 = static_cast<size_t>(v0 & mask) * size_, row1 = static_cast<size_t>((v0 + 1) & mask) * size_;
    const int c0 = u0 & mask, c1 = (u0 + 1) & mask;
    const float top = t[row0 + c0] + su * (t[row0 + c1] - t[row0 + c0]);
    const float bottom = t[row1 + c0] + su * (t[row1 + c1] - t[row1 + c0]);
    return top + sv * (bottom - top);
  }
  // Per-pixel helpers without libm calls (floorf and ilogb are not inlined at baseline x86-64).
  static int floorToInt(float v) {
    const int i = static_cast<int>(v);
    return i - (v < static_cast<float>(i));
  }
  /*! floor(log2(v)) for a normal positive float. */
  static int binaryExponent(float v) {
    std::uint32_t bits;
    std::memcpy(&bits, &v, sizeof(bits));
    return static_cast<int>((bits >> 23) & 0xFF) - 127;
  }

  int size_ = 0;
  int max_level_ = 0;
  float inv_texel_m_ = 1.0f;
  std::vector<std::vector<float>> levels_;
  std::vector<float> level_scale_;  // 2^-level
};

}  // namespace sim
}  // namespace beacon_landing
