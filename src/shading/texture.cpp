// Texture sampling as OpenGL 2.1 §3.8.8-§3.8.9 and Table 3.22 define it (include/glint/texture.h).
#include <glint/texture.h>

#include <glint/error.h>

#include <algorithm>
#include <cstring>
#include <emmintrin.h>
#include <cmath>
#include <limits>

namespace glint {

std::shared_ptr<const TextureImage> linearizedImage(const TextureImage& image) {
  GLINT_CHECK(!image.levels.empty());
  std::uint8_t table[256];
  for (int v = 0; v < 256; ++v) {
    const double c = v / 255.0;
    const double linear = c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
    table[v] = std::uint8_t(std::lround(linear * 255.0));
  }
  auto out = std::make_shared<TextureImage>();
  out->name = image.name + " (linear)";
  out->levels.push_back(image.levels[0]);
  std::vector<std::uint8_t>& rgba = out->levels[0].rgba;
  for (std::size_t i = 0; i < rgba.size(); ++i)
    if (i % 4 != 3) rgba[i] = table[rgba[i]];
  buildMipmaps(*out);
  return out;
}

void buildMipmaps(TextureImage& image) {
  GLINT_CHECK(!image.levels.empty());
  image.levels.resize(1);
  const TextureLevel& base = image.levels[0];
  GLINT_CHECK(base.width > 0 && base.height > 0 &&
              base.rgba.size() == std::size_t(base.width) * std::size_t(base.height) * 4);
  while (image.levels.back().width > 1 || image.levels.back().height > 1) {
    const TextureLevel& src = image.levels.back();
    TextureLevel dst;
    dst.width = std::max(1, src.width / 2);
    dst.height = std::max(1, src.height / 2);
    dst.rgba.resize(std::size_t(dst.width) * std::size_t(dst.height) * 4);
    for (int j = 0; j < dst.height; ++j) {
      const int j0 = std::min(2 * j, src.height - 1), j1 = std::min(2 * j + 1, src.height - 1);
      for (int i = 0; i < dst.width; ++i) {
        const int i0 = std::min(2 * i, src.width - 1), i1 = std::min(2 * i + 1, src.width - 1);
        auto at = [&](int x, int y, int c) { return unsigned(src.rgba[(std::size_t(y) * std::size_t(src.width) + std::size_t(x)) * 4 + std::size_t(c)]); };
        for (int c = 0; c < 4; ++c) {
          const unsigned sum = at(i0, j0, c) + at(i1, j0, c) + at(i0, j1, c) + at(i1, j1, c);
          dst.rgba[(std::size_t(j) * std::size_t(dst.width) + std::size_t(i)) * 4 + std::size_t(c)] = std::uint8_t((sum + 2) / 4);
        }
      }
    }
    image.levels.push_back(std::move(dst));
  }
}

float textureLod(const TextureImage& image, float dsdx, float dtdx, float dsdy, float dtdy) {
  const float w = float(image.width()), h = float(image.height());
  const float dudx = dsdx * w, dvdx = dtdx * h, dudy = dsdy * w, dvdy = dtdy * h;
  // log2(rho) = log2(rho^2) / 2: one logarithm, no square roots.
  const float rho2 = std::max(dudx * dudx + dvdx * dvdx, dudy * dudy + dvdy * dvdy);
  return rho2 > 0.0f ? 0.5f * std::log2(rho2) : -std::numeric_limits<float>::infinity();
}

namespace {

// A texel index wrapped into [0, size) (§3.8.7; mirrored repeat reflects every other period).
inline int wrapIndex(TextureWrap wrap, long long i, int size) {
  switch (wrap) {
    case TextureWrap::Repeat: {
      if ((size & (size - 1)) == 0) return int(i & (size - 1));  // a power of two: two's complement wraps
      long long m = i % size;
      return int(m < 0 ? m + size : m);
    }
    case TextureWrap::ClampToEdge: return int(std::clamp<long long>(i, 0, size - 1));
    case TextureWrap::MirroredRepeat: {
      const long long period = 2LL * size;
      long long m = i % period;
      if (m < 0) m += period;
      return int(m < size ? m : period - 1 - m);
    }
  }
  return 0;
}

// Coordinates this far out repeat the same texels; clamping keeps floor() within a long long.
constexpr float kCoordLimit = 1e9f;

// The two neighbours i and i + 1 wrapped, with one division for repeat (the common case).
inline void wrapPair(TextureWrap wrap, long long i, int size, int& a, int& b) {
  if (wrap == TextureWrap::Repeat) {
    a = wrapIndex(wrap, i, size);
    b = a + 1 == size ? 0 : a + 1;
    return;
  }
  a = wrapIndex(wrap, i, size);
  b = wrapIndex(wrap, i + 1, size);
}

// floor(x) for |x| < 2^62 without a libm call (x86-64's baseline has no rounding instruction).
inline long long floorToInt(float x) {
  const long long i = (long long)x;  // truncates towards zero
  return i - (x < float(i) ? 1 : 0);
}

// One texel's RGBA as floats 0..255 (SSE2: widen the four bytes).
inline __m128 texel255(const TextureLevel& level, int i, int j) {
  std::uint32_t v;
  std::memcpy(&v, &level.rgba[(std::size_t(j) * std::size_t(level.width) + std::size_t(i)) * 4], 4);
  const __m128i zero = _mm_setzero_si128();
  const __m128i x = _mm_unpacklo_epi16(_mm_unpacklo_epi8(_mm_cvtsi32_si128(int(v)), zero), zero);
  return _mm_cvtepi32_ps(x);
}

// The level's filtered texel at (s, t), RGBA 0..255.
__m128 sampleLevel(const Texture& tex, const TextureLevel& level, bool linear, float s, float t) {
  const float u = std::clamp(s, -kCoordLimit, kCoordLimit) * float(level.width);
  const float v = std::clamp(t, -kCoordLimit, kCoordLimit) * float(level.height);
  if (!linear) {
    const int i = wrapIndex(tex.wrapS, floorToInt(u), level.width);
    const int j = wrapIndex(tex.wrapT, floorToInt(v), level.height);
    return texel255(level, i, j);
  }
  const long long uf = floorToInt(u - 0.5f), vf = floorToInt(v - 0.5f);
  const float a = (u - 0.5f) - float(uf), b = (v - 0.5f) - float(vf);
  int i0, i1, j0, j1;
  wrapPair(tex.wrapS, uf, level.width, i0, i1);
  wrapPair(tex.wrapT, vf, level.height, j0, j1);
  const __m128 w00 = _mm_set1_ps((1.0f - a) * (1.0f - b)), w10 = _mm_set1_ps(a * (1.0f - b));
  const __m128 w01 = _mm_set1_ps((1.0f - a) * b), w11 = _mm_set1_ps(a * b);
  const __m128 top = _mm_add_ps(_mm_mul_ps(w00, texel255(level, i0, j0)), _mm_mul_ps(w10, texel255(level, i1, j0)));
  const __m128 bottom = _mm_add_ps(_mm_mul_ps(w01, texel255(level, i0, j1)), _mm_mul_ps(w11, texel255(level, i1, j1)));
  return _mm_add_ps(top, bottom);
}

glm::vec4 unit(__m128 v255) {
  glm::vec4 out;
  _mm_storeu_ps(&out[0], _mm_mul_ps(v255, _mm_set1_ps(1.0f / 255.0f)));
  return out;
}

}  // namespace

glm::vec4 sampleTexture(const Texture& tex, float s, float t, float lambda) {
  const TextureImage& image = *tex.image;
  if (!std::isfinite(s)) s = 0.0f;
  if (!std::isfinite(t)) t = 0.0f;
  const TextureFilter min = tex.minFilter;
  const bool magLinear = tex.magFilter == TextureFilter::Linear;
  const float c = magLinear && (min == TextureFilter::NearestMipmapNearest || min == TextureFilter::LinearMipmapNearest) ? 0.5f : 0.0f;
  if (!(lambda > c)) return unit(sampleLevel(tex, image.levels[0], magLinear, s, t));  // magnification (NaN too)
  const int q = int(image.levels.size()) - 1;
  switch (min) {
    case TextureFilter::Nearest: return unit(sampleLevel(tex, image.levels[0], false, s, t));
    case TextureFilter::Linear: return unit(sampleLevel(tex, image.levels[0], true, s, t));
    case TextureFilter::NearestMipmapNearest:
    case TextureFilter::LinearMipmapNearest: {
      const bool linear = min == TextureFilter::LinearMipmapNearest;
      int d = 0;
      if (lambda > 0.5f) d = lambda <= float(q) + 0.5f ? int(std::ceil(lambda + 0.5f)) - 1 : q;
      return unit(sampleLevel(tex, image.levels[std::size_t(std::clamp(d, 0, q))], linear, s, t));
    }
    case TextureFilter::NearestMipmapLinear:
    case TextureFilter::LinearMipmapLinear: {
      const bool linear = min == TextureFilter::LinearMipmapLinear;
      if (lambda >= float(q)) return unit(sampleLevel(tex, image.levels[std::size_t(q)], linear, s, t));
      const int d1 = int(std::floor(lambda));
      const float f = lambda - float(d1);
      const __m128 t1 = sampleLevel(tex, image.levels[std::size_t(d1)], linear, s, t);
      const __m128 t2 = sampleLevel(tex, image.levels[std::size_t(d1 + 1)], linear, s, t);
      return unit(_mm_add_ps(_mm_mul_ps(_mm_set1_ps(1.0f - f), t1), _mm_mul_ps(_mm_set1_ps(f), t2)));
    }
  }
  return glm::vec4(0.0f);
}

MaterialMaps materialMaps(const Material& m) {
  auto usable = [](const std::optional<Texture>& t) { return t && t->image && !t->image->levels.empty() ? &*t : nullptr; };
  MaterialMaps maps;
  maps.base = usable(m.texture);
  maps.metallicRoughness = usable(m.metallicRoughnessTexture);
  maps.normal = usable(m.normalTexture);
  maps.occlusion = usable(m.occlusionTexture);
  const PbrMaterial pbr = m.pbr.value_or(PbrMaterial{});
  maps.normalScale = pbr.normalScale;
  maps.occlusionStrength = pbr.occlusionStrength;
  return maps;
}

}  // namespace glint
