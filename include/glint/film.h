// The float film renderers write into, and the one encoder that turns it into output values.
#pragma once
#include <glint/image.h>
#include <glint/scene.h>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace glint {

// Linear RGBA floats, row 0 the top row. Values are not clamped: over 1 or non-finite is allowed
// until output (the encoder clamps 8-bit outputs; EXR keeps them).
struct Film {
  int width = 0;
  int height = 0;
  std::vector<float> rgba;  // width * height * 4

  Film() = default;
  Film(int w, int h) : width(w), height(h), rgba(std::size_t(w) * std::size_t(h) * 4, 0.0f) {}
  float* pixel(int x, int y) { return &rgba[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4]; }
  const float* pixel(int x, int y) const {
    return &rgba[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4];
  }
};

// The one place linear values become output values: rgb * exposure, then (8-bit outputs) the
// transfer function and toUnorm8; alpha is never exposed nor transferred (toUnorm8 only).
// Exposure 1 is exact (c * 1.0f == c), so it gives the bytes toUnorm8/linearToSrgb always gave.
struct Encoder {
  float exposure = 1.0f;
  Encoding encoding = Encoding::Linear;

  // NaN becomes 0, values over 1 (and +inf) 255.
  std::uint8_t channel(float linear) const {
    const float c = exposure * linear;
    return toUnorm8(encoding == Encoding::Srgb ? linearToSrgb(c) : c);
  }
  static std::uint8_t alpha(float a) { return toUnorm8(a); }
  // n RGBA pixels from `rgba` (4n floats) to `out` (4n bytes).
  void encodeRow(const float* rgba, int n, std::uint8_t* out) const;
};

Encoder encoderFor(const ImageSettings& image);
Image encode(const Film& film, const Encoder& encoder);

// The exact inverse of an exposure-1 encoder on 8-bit values, for backends whose framebuffer is
// already encoded 8-bit (the gl backend): encode(decode(img, e), Encoder{1, e}) == img byte for
// byte, for both encodings and every value of every channel. Alpha decodes linearly (v / 255).
Film decode(const Image& image, Encoding encoding);

}  // namespace glint
