#include <glint/film.h>

#include <glint/error.h>

#include <array>
#include <cmath>
#include <cstring>

namespace glint {

namespace {

// The linear encoding of n RGBA pixels: exactly channel() and alpha() (rgb times exposure, alpha
// times 1, which is exact; toUnorm8 written out so that the loop vectorizes).
__attribute__((target_clones("avx2", "default"))) void encodeLinear(const float* in, std::size_t n, float exposure,
                                                                   std::uint8_t* out) {
  for (std::size_t p = 0; p < n; ++p)
    for (std::size_t k = 0; k < 4; ++k) {
      float c = (k == 3 ? 1.0f : exposure) * in[4 * p + k];
      c = c > 0.0f ? c : 0.0f;  // NaN becomes 0
      c = c < 1.0f ? c : 1.0f;
      const float f = c * (255.0f / 256.0f) + 32768.0f;
      std::uint32_t bits;
      std::memcpy(&bits, &f, sizeof bits);
      out[4 * p + k] = std::uint8_t(bits);
    }
}

}  // namespace

void Encoder::encodeRow(const float* rgba, int n, std::uint8_t* out) const {
  if (encoding == Encoding::Linear) {
    encodeLinear(rgba, std::size_t(n), exposure, out);
    return;
  }
  for (int i = 0; i < n; ++i) {
    const float* p = rgba + std::size_t(i) * 4;
    std::uint8_t* o = out + std::size_t(i) * 4;
    o[0] = channel(p[0]);
    o[1] = channel(p[1]);
    o[2] = channel(p[2]);
    o[3] = alpha(p[3]);
  }
}

Encoder encoderFor(const ImageSettings& image) { return Encoder{image.exposure, image.encoding}; }

Image encode(const Film& film, const Encoder& encoder) {
  GLINT_CHECK(film.rgba.size() == std::size_t(film.width) * std::size_t(film.height) * 4);
  Image image(film.width, film.height);
  for (int y = 0; y < film.height; ++y) encoder.encodeRow(film.pixel(0, y), film.width, image.pixel(0, y));
  return image;
}

namespace {

using DecodeTable = std::array<float, 256>;

// For each byte v the linear value whose exposure-1 encoding is v: the analytic inverse of the
// transfer function at v / 255 (IEC 61966-2-1 for sRGB, in double). That round-trips every byte
// today; should the encoder's float rounding ever land it on a neighbour, it is stepped one float
// at a time towards v (the encoder is monotonic, so this ends).
DecodeTable makeDecodeTable(Encoding encoding) {
  const Encoder encoder{1.0f, encoding};
  DecodeTable table{};
  for (int v = 0; v < 256; ++v) {
    const double s = v / 255.0;
    const double linear =
        encoding == Encoding::Srgb ? (s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4)) : s;
    float c = float(linear);
    for (int got = encoder.channel(c); got != v; got = encoder.channel(c))
      c = std::nextafter(c, got < v ? 2.0f : -1.0f);
    table[std::size_t(v)] = c;
  }
  return table;
}

const DecodeTable& decodeTable(Encoding encoding) {
  static const DecodeTable linear = makeDecodeTable(Encoding::Linear);
  static const DecodeTable srgb = makeDecodeTable(Encoding::Srgb);
  return encoding == Encoding::Srgb ? srgb : linear;
}

}  // namespace

Film decode(const Image& image, Encoding encoding) {
  GLINT_CHECK(image.rgba.size() == std::size_t(image.width) * std::size_t(image.height) * 4);
  const DecodeTable& colour = decodeTable(encoding);
  const DecodeTable& alpha = decodeTable(Encoding::Linear);
  Film film(image.width, image.height);
  for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
    for (std::size_t k = 0; k < 3; ++k) film.rgba[i + k] = colour[image.rgba[i + k]];
    film.rgba[i + 3] = alpha[image.rgba[i + 3]];
  }
  return film;
}

}  // namespace glint
