// An 8-bit RGBA image, top row first, as written to PNG.
#pragma once
#include <cstdint>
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

// Float colour in [0,1] to an 8-bit value, rounded to nearest (as Mesa's unorm conversion).
inline std::uint8_t toUnorm8(float c) {
  c = c < 0.0f ? 0.0f : (c > 1.0f ? 1.0f : c);
  return static_cast<std::uint8_t>(c * 255.0f + 0.5f);
}

// The sRGB transfer function (IEC 61966-2-1) for a linear value in [0,1].
float linearToSrgb(float c);

}  // namespace glint
