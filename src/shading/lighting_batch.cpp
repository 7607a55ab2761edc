// shade() + combine() of lighting_model.cpp, lane by lane: every statement below is the one of
// shade() named in its comment, with its branches per lane turned into selects. Branches that are
// the same for every lane (the light's kind, the reflection and viewer models) stay branches.
#include "shading/lighting_batch.h"

#include <cstdint>
#include <cstring>

namespace glint {

namespace {

using F8 = float __attribute__((vector_size(32)));
using I8 = std::int32_t __attribute__((vector_size(32)));

#define GLINT_INLINE inline __attribute__((always_inline))

GLINT_INLINE F8 load(const float* p) {
  F8 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
GLINT_INLINE void store(float* p, F8 v) { std::memcpy(p, &v, sizeof v); }
GLINT_INLINE F8 splat(float s) { return F8{} + s; }
GLINT_INLINE F8 select(I8 mask, F8 a, F8 b) { return mask ? a : b; }
GLINT_INLINE F8 vsqrt(F8 x) {
  F8 r;
  for (int i = 0; i < kBatch; ++i) r[i] = __builtin_sqrtf(x[i]);
  return r;
}
GLINT_INLINE I8 asInt(F8 x) {
  I8 i;
  std::memcpy(&i, &x, sizeof i);
  return i;
}
GLINT_INLINE F8 asFloat(I8 i) {
  F8 x;
  std::memcpy(&x, &i, sizeof x);
  return x;
}

struct V3 {
  F8 x, y, z;
};
GLINT_INLINE F8 dot(const V3& a, const V3& b) { return (a.x * b.x + a.y * b.y) + a.z * b.z; }  // glm's order
GLINT_INLINE V3 normalize(const V3& v) {  // glm: v * inversesqrt(dot(v, v))
  const F8 s = 1.0f / vsqrt(dot(v, v));
  return {v.x * s, v.y * s, v.z * s};
}

// log2(x) for normal x > 0: x = m 2^e with m in [sqrt(1/2), sqrt(2)), log2 m = (2 / ln 2)
// atanh(s), s = (m - 1) / (m + 1), |s| <= 0.172, by its series to s^9 (truncation below 4e-10).
GLINT_INLINE F8 log2Positive(F8 x) {
  const I8 bits = asInt(x);
  I8 e = ((bits >> 23) & 0xff) - 127;
  F8 m = asFloat((bits & 0x007fffff) | 0x3f800000);  // [1, 2)
  const I8 big = m > 1.41421356f;
  m = select(big, m * 0.5f, m);
  e = e + (big & 1);
  const F8 s = (m - 1.0f) / (m + 1.0f);
  const F8 s2 = s * s;
  constexpr float c1 = 2.88539008177792681f;  // 2 / ln 2
  const F8 series = s * (c1 + s2 * (c1 / 3.0f + s2 * (c1 / 5.0f + s2 * (c1 / 7.0f + s2 * (c1 / 9.0f)))));
  return __builtin_convertvector(e, F8) + series;
}

// 2^t: t = n + f with n = round(t), |f| <= 1/2; 2^f = e^g, g = f ln 2, by Taylor to g^7
// (truncation below 6e-9); 2^n from the exponent bits. t is clamped to [-126, 126].
GLINT_INLINE F8 exp2Clamped(F8 t) {
  t = select(t < -126.0f, splat(-126.0f), t);
  t = select(t > 126.0f, splat(126.0f), t);
  const F8 n = (t + 12582912.0f) - 12582912.0f;  // round to nearest (1.5 * 2^23)
  const F8 g = (t - n) * 0.693147180559945309f;
  const F8 p =
      1.0f +
      g * (1.0f + g * (0.5f + g * (1.0f / 6.0f + g * (1.0f / 24.0f + g * (1.0f / 120.0f + g * (1.0f / 720.0f + g * (1.0f / 5040.0f)))))));
  const I8 scale = (__builtin_convertvector(n, I8) + 127) << 23;
  return p * asFloat(scale);
}

// powUnit(x, y) of lighting_model.cpp: x^0 = 1, also for x = 0; 0 for x <= 0 (or NaN).
GLINT_INLINE F8 powUnit(F8 x, float y) {
  if (y == 0.0f) return splat(1.0f);
  const I8 positive = x > 0.0f;
  const F8 safe = select(positive, x, splat(1.0f));
  return select(positive, exp2Clamped(y * log2Positive(safe)), splat(0.0f));
}

GLINT_INLINE F8 clamp01(F8 c) {  // glm::clamp(c, 0, 1) = min(max(c, 0), 1) with glm's comparisons
  c = select(c < 0.0f, splat(0.0f), c);
  return select(1.0f < c, splat(1.0f), c);
}

}  // namespace

__attribute__((target_clones("avx2", "default"))) void shadeBatch(const LightingState& state, const PreparedMaterial& m,
                                                                 const SurfaceBatch& in, ColorBatch& out) {
  const bool separate = state.model.colorControl == ColorControl::SeparateSpecular;
  const V3 p{load(in.px), load(in.py), load(in.pz)};
  const V3 n{load(in.nx), load(in.ny), load(in.nz)};
  // V: normalize(-pEye) for the local viewer, else (0, 0, 1).
  const V3 v = state.model.localViewer ? normalize(V3{-p.x, -p.y, -p.z}) : V3{splat(0.0f), splat(0.0f), splat(1.0f)};
  V3 primary{splat(m.sceneColor.x), splat(m.sceneColor.y), splat(m.sceneColor.z)};
  V3 secondary{splat(0.0f), splat(0.0f), splat(0.0f)};

  for (std::size_t i = 0; i < state.lights.size(); ++i) {
    const EyeLight& l = state.lights[i];
    const LightProducts& prod = m.products[i];
    V3 L;
    F8 attSpot = splat(1.0f);
    if (l.directional) {
      L = {splat(l.position.x), splat(l.position.y), splat(l.position.z)};
    } else {
      const V3 d{l.position.x - p.x, l.position.y - p.y, l.position.z - p.z};
      const F8 dist = vsqrt(dot(d, d));  // glm::length
      L = {d.x / dist, d.y / dist, d.z / dist};
      if (l.attenuated)  // eq. 2.2
        attSpot = 1.0f / ((l.attenuation.x + l.attenuation.y * dist) + (l.attenuation.z * dist) * dist);
    }
    I8 inside = I8{} - 1;  // every lane
    if (l.spot) {  // eq. 2.3; lanes outside the cone get nothing from this light
      const V3 minusL{-L.x, -L.y, -L.z};
      const V3 s{splat(l.spotDirection.x), splat(l.spotDirection.y), splat(l.spotDirection.z)};
      const F8 t = dot(minusL, s);
      inside = ~(t < l.cosCutoff);  // scalar: `if (t < cosCutoff) continue`
      attSpot = attSpot * powUnit(t, l.spotExponent);
    }
    V3 c{splat(prod.ambient.x), splat(prod.ambient.y), splat(prod.ambient.z)};
    const F8 nDotL = dot(n, L);
    const I8 lit = nDotL > 0.0f;  // f_i
    V3 cLit{c.x + nDotL * prod.diffuse.x, c.y + nDotL * prod.diffuse.y, c.z + nDotL * prod.diffuse.z};
    F8 base;
    if (state.reflection == Reflection::BlinnPhong) {
      V3 h;
      if (l.directional && !state.model.localViewer)
        h = {splat(l.halfInfinite.x), splat(l.halfInfinite.y), splat(l.halfInfinite.z)};
      else
        h = normalize(V3{L.x + v.x, L.y + v.y, L.z + v.z});
      base = dot(n, h);
    } else {
      const F8 twoNDotL = 2.0f * nDotL;
      const V3 r{twoNDotL * n.x - L.x, twoNDotL * n.y - L.y, twoNDotL * n.z - L.z};
      base = dot(r, v);
    }
    base = select(base > 0.0f, base, splat(0.0f));
    const F8 power = powUnit(base, m.shininess);
    const V3 spec{power * prod.specular.x, power * prod.specular.y, power * prod.specular.z};
    if (separate) {
      const I8 add = lit & inside;
      secondary = {select(add, secondary.x + attSpot * spec.x, secondary.x),
                   select(add, secondary.y + attSpot * spec.y, secondary.y),
                   select(add, secondary.z + attSpot * spec.z, secondary.z)};
    } else {
      cLit = {cLit.x + spec.x, cLit.y + spec.y, cLit.z + spec.z};
    }
    c = {select(lit, cLit.x, c.x), select(lit, cLit.y, c.y), select(lit, cLit.z, c.z)};
    primary = {select(inside, primary.x + attSpot * c.x, primary.x), select(inside, primary.y + attSpot * c.y, primary.y),
               select(inside, primary.z + attSpot * c.z, primary.z)};
  }

  // combine(): clamp01(clamp01(primary) + clamp01(secondary)), alpha the material's.
  store(out.r, clamp01(clamp01(primary.x) + clamp01(secondary.x)));
  store(out.g, clamp01(clamp01(primary.y) + clamp01(secondary.y)));
  store(out.b, clamp01(clamp01(primary.z) + clamp01(secondary.z)));
  const float alpha = m.alpha < 0.0f ? 0.0f : (1.0f < m.alpha ? 1.0f : m.alpha);
  store(out.a, splat(alpha));
}

}  // namespace glint
