#include <glint/image.h>

#include <cmath>

namespace glint {

// IEC 61966-2-1 sRGB encoding.
float linearToSrgb(float c) {
  c = c < 0.0f ? 0.0f : (c > 1.0f ? 1.0f : c);
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

}  // namespace glint
