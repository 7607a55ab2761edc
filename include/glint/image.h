// An 8-bit RGBA image, top row first, as written to PNG.
#pragma once
#include <cstdint>
#include <cstring>
#include <vector>

namespace glint {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4, row 0 is the top row

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgba(std::size_t(w) * std::size_t(h) * 4, 0) {}
  std::uint8_t* pixel(int x, int y) { return &rgba[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4]; }
  const std::uint8_t* pixel(int x, int y) const {
    return &rgba[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4];
  }
};

// Float colour to an 8-bit value: clamped to [0,1], then rounded to nearest with ties to even,
// exactly as Mesa converts (util's float_to_ubyte): c * 255/256 + 2^15 has a float spacing of
// 1/256, so the hardware's round-to-nearest-even leaves round(c * 255) in the low mantissa bits.
inline std::uint8_t toUnorm8(float c) {
  c = !(c > 0.0f) ? 0.0f : (c > 1.0f ? 1.0f : c);  // NaN becomes 0
  float f = c * (255.0f / 256.0f) + 32768.0f;
  std::uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  return static_cast<std::uint8_t>(bits & 0xFFu);
}

// N colours (planar r, g, b, a) as 8-bit RGBA words, red in the low byte: toUnorm8(exposure * c)
// for each colour channel and toUnorm8(a), the bytes Encoder gives for Encoding::Linear. Written
// out so that it vectorizes in the instruction set of its caller (always inlined); the same IEEE
// operations on every one, so the same bytes.
template <int N>
inline __attribute__((always_inline)) void encodeLinear8(const float* r, const float* g, const float* b, const float* a,
                                                         float exposure, std::uint32_t* out) {
  for (int j = 0; j < N; ++j)
    out[j] = std::uint32_t(toUnorm8(exposure * r[j])) | std::uint32_t(toUnorm8(exposure * g[j])) << 8 |
             std::uint32_t(toUnorm8(exposure * b[j])) << 16 | std::uint32_t(toUnorm8(a[j])) << 24;
}

// The sRGB transfer function (IEC 61966-2-1) for a linear value in [0,1].
float linearToSrgb(float c);

}  // namespace glint
