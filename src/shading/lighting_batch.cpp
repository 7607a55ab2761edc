// shade() + combine() of lighting_model.cpp, lane by lane: every statement below is the one of
// shade() named in its comment, with its branches per lane turned into selects. Branches that are
// the same for every lane (the light's kind, the reflection and viewer models) stay branches.
#include "shading/lighting_batch.h"

#include <glint/error.h>
#include <glint/image.h>

#include <atomic>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <vector>

namespace glint {

namespace {

using F4 = float __attribute__((vector_size(16)));
using I4 = std::int32_t __attribute__((vector_size(16)));
using F8 = float __attribute__((vector_size(32)));
using I8 = std::int32_t __attribute__((vector_size(32)));
using F16 = float __attribute__((vector_size(64)));
using I16 = std::int32_t __attribute__((vector_size(64)));

#define GLINT_INLINE inline __attribute__((always_inline))

// Two registers of lanes computed side by side: every operation on a P2 is the operation on each
// half, so a half's bits are those of its lanes alone. Lighting two batches at once this way
// interleaves their dependency chains (x^y's polynomials, the normalizations), which one batch
// alone leaves waiting on their latency: the AVX-512 path lights 32 lanes as a P2 of F16.
template <class V>
struct P2 {
  V a, b;
};
template <class S>
constexpr bool kScalar = std::is_arithmetic_v<S>;
#define GLINT_P2_OP(op)                                                                         \
  template <class V>                                                                            \
  GLINT_INLINE auto operator op(P2<V> x, P2<V> y) {                                             \
    return P2<decltype(x.a op y.a)>{x.a op y.a, x.b op y.b};                                    \
  }                                                                                             \
  template <class V, class S, std::enable_if_t<kScalar<S>, int> = 0>                            \
  GLINT_INLINE auto operator op(P2<V> x, S s) {                                                 \
    return P2<decltype(x.a op s)>{x.a op s, x.b op s};                                          \
  }                                                                                             \
  template <class V, class S, std::enable_if_t<kScalar<S>, int> = 0>                            \
  GLINT_INLINE auto operator op(S s, P2<V> x) {                                                 \
    return P2<decltype(s op x.a)>{s op x.a, s op x.b};                                          \
  }
GLINT_P2_OP(+)
GLINT_P2_OP(-)
GLINT_P2_OP(*)
GLINT_P2_OP(/)
GLINT_P2_OP(&)
GLINT_P2_OP(|)
GLINT_P2_OP(>>)
GLINT_P2_OP(<<)
GLINT_P2_OP(<)
GLINT_P2_OP(>)
GLINT_P2_OP(==)
#undef GLINT_P2_OP
template <class V>
GLINT_INLINE P2<V> operator-(P2<V> x) {
  return {-x.a, -x.b};
}
template <class V>
GLINT_INLINE P2<V> operator~(P2<V> x) {
  return {~x.a, ~x.b};
}
// __builtin_convertvector, half by half for a P2.
template <class To>
struct Convert {
  template <class From>
  static GLINT_INLINE To from(From x) {
    return __builtin_convertvector(x, To);
  }
};
template <class V>
struct Convert<P2<V>> {
  template <class From>
  static GLINT_INLINE P2<V> from(P2<From> x) {
    return {__builtin_convertvector(x.a, V), __builtin_convertvector(x.b, V)};
  }
};

// The lane types: 16 lanes (AVX-512), groups of 8 (AVX2) or of 4 (SSE2). Each path computes
// every lane with the same operations as the others of its kind (fused or not), so their results
// are the same bits.
template <class F>
struct LaneTraits;
template <>
struct LaneTraits<F4> {
  using I = I4;
  static constexpr int n = 4;
};
template <>
struct LaneTraits<F8> {
  using I = I8;
  static constexpr int n = 8;
};
template <>
struct LaneTraits<F16> {
  using I = I16;
  static constexpr int n = 16;
};
template <>
struct LaneTraits<P2<F16>> {
  using I = P2<I16>;
  static constexpr int n = 32;
};
using F16x2 = P2<F16>;

template <class F>
GLINT_INLINE F load(const float* p) {
  F v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <class F>
GLINT_INLINE void store(float* p, F v) {
  std::memcpy(p, &v, sizeof v);
}
template <class F>
GLINT_INLINE F splat(float s) {
  return F{} + s;
}
template <class F, class I>
GLINT_INLINE F select(I mask, F a, F b) {
  return mask ? a : b;
}
template <class F>
GLINT_INLINE F vsqrt(F x) {
  F r;
  for (int i = 0; i < LaneTraits<F>::n; ++i) r[i] = __builtin_sqrtf(x[i]);
  return r;
}
template <class V>
GLINT_INLINE P2<V> vsqrt(P2<V> x) {
  return {vsqrt(x.a), vsqrt(x.b)};
}
template <class V, class M>
GLINT_INLINE P2<V> select(P2<M> mask, P2<V> a, P2<V> b) {
  return {select(mask.a, a.a, b.a), select(mask.b, a.b, b.b)};
}
template <class F, class I = typename LaneTraits<F>::I>
GLINT_INLINE I asInt(F x) {
  I i;
  std::memcpy(&i, &x, sizeof i);
  return i;
}
template <class F, class I>
GLINT_INLINE F asFloat(I i) {
  F x;
  std::memcpy(&x, &i, sizeof x);
  return x;
}

template <class F>
struct V3 {
  F x, y, z;
};

// The eye position and normal of lanes lane0 .. lane0 + n - 1: loaded, or perspective-divided as
// PerspectiveLanes says (the same IEEE operations per lane on every F).
template <class F, int N>
GLINT_INLINE void pointAt(const SurfaceLanes<N>& in, int lane0, V3<F>& p, V3<F>& n) {
  p = {load<F>(in.px + lane0), load<F>(in.py + lane0), load<F>(in.pz + lane0)};
  n = {load<F>(in.nx + lane0), load<F>(in.ny + lane0), load<F>(in.nz + lane0)};
}
template <class F>
GLINT_INLINE void pointAt(const PerspectiveLanes& in, int lane0, V3<F>& p, V3<F>& n) {
  const F w = 1.0f / load<F>(in.invW + lane0);
  p = {load<F>(in.p[0] + lane0) * w, load<F>(in.p[1] + lane0) * w, load<F>(in.p[2] + lane0) * w};
  const V3<F> m{load<F>(in.n[0] + lane0) * w, load<F>(in.n[1] + lane0) * w, load<F>(in.n[2] + lane0) * w};
  const float sign = in.negate ? -1.0f : 1.0f;
  if (!in.renormalize) {
    n = {m.x * sign, m.y * sign, m.z * sign};
    return;
  }
  const F len = vsqrt((m.x * m.x + m.y * m.y) + m.z * m.z);  // glm::length
  const auto ok = len > 0.0f;
  const F d = select(ok, len, splat<F>(1.0f)), zero = splat<F>(0.0f);
  n = {select(ok, (m.x / d) * sign, zero), select(ok, (m.y / d) * sign, zero), select(ok, (m.z / d) * sign, zero)};
}
// a * b + c: rounded twice, or once (fused) on the FMA path.
template <bool Fma = false, class F>
GLINT_INLINE F madd(F a, F b, F c) {
  if constexpr (Fma) {
    F r;
    for (int i = 0; i < LaneTraits<F>::n; ++i) r[i] = __builtin_fmaf(a[i], b[i], c[i]);  // vfmadd
    return r;
  } else {
    return a * b + c;
  }
}
template <bool Fma = false, class V>
GLINT_INLINE P2<V> madd(P2<V> a, P2<V> b, P2<V> c) {
  return {madd<Fma>(a.a, b.a, c.a), madd<Fma>(a.b, b.b, c.b)};
}
template <bool Fma = false, class F>
GLINT_INLINE F madd(F a, float b, float c) {
  return madd<Fma>(a, splat<F>(b), splat<F>(c));
}

template <bool Fma = false, class F>
GLINT_INLINE F dot(const V3<F>& a, const V3<F>& b) {
  if constexpr (Fma) return madd<Fma>(a.z, b.z, madd<Fma>(a.y, b.y, a.x * b.x));
  return (a.x * b.x + a.y * b.y) + a.z * b.z;  // glm's order
}
template <bool Fma = false, class F>
GLINT_INLINE V3<F> normalize(const V3<F>& v) {  // glm: v * inversesqrt(dot(v, v))
  const F s = 1.0f / vsqrt(dot<Fma>(v, v));
  return {v.x * s, v.y * s, v.z * s};
}
// v / s, as shade() divides (each component); the FMA path divides once and multiplies.
template <bool Fma = false, class F>
GLINT_INLINE V3<F> over(const V3<F>& v, F s) {
  if constexpr (Fma) {
    const F inv = 1.0f / s;
    return {v.x * inv, v.y * inv, v.z * inv};
  }
  return {v.x / s, v.y / s, v.z / s};
}
// A positional light seen from p: L the unit vector toward it, and the distance returned.
template <bool Fma, class F>
GLINT_INLINE F towardLight(const EyeLight& l, const V3<F>& p, V3<F>& L) {
  const V3<F> d{l.position.x - p.x, l.position.y - p.y, l.position.z - p.z};
  const F dist = vsqrt(dot<Fma>(d, d));  // glm::length
  L = over<Fma>(d, dist);
  return dist;
}
template <class F>
GLINT_INLINE V3<F> splat3(const glm::vec3& v) {
  return {splat<F>(v.x), splat<F>(v.y), splat<F>(v.z)};
}

// The polynomials of x^y below are evaluated by Estrin's scheme (pairs of terms combined in a
// tree), not Horner's: the same terms, but the dependency chain is about half as long, which is
// what bounds their speed (a batch's lights are evaluated one after another).

// log2(x) for normal x > 0: x = m 2^e with m in [sqrt(1/2), sqrt(2)), log2 m = (2 / ln 2)
// atanh(s), s = (m - 1) / (m + 1), |s| <= 0.172, by its series to s^9 (truncation below 4e-10).
template <bool Fma = false, class F>
GLINT_INLINE F log2Positive(F x) {
  using I = typename LaneTraits<F>::I;
  const I bits = asInt(x);
  I e = ((bits >> 23) & 0xff) - 127;
  F m = asFloat<F>((bits & 0x007fffff) | 0x3f800000);  // [1, 2)
  const I big = m > 1.41421356f;
  m = select(big, m * 0.5f, m);
  e = e + (big & 1);
  const F s = (m - 1.0f) / (m + 1.0f);
  const F s2 = s * s, s4 = s2 * s2;
  constexpr float c1 = 2.88539008177792681f;  // 2 / ln 2
  // c1 + c3 s2 + c5 s4 + c7 s6 + c9 s8 = (c1 + c3 s2) + s4 ((c5 + c7 s2) + c9 s4)
  const F low = madd<Fma>(s2, c1 / 3.0f, c1);
  const F high = madd<Fma>(s4, splat<F>(c1 / 9.0f), madd<Fma>(s2, c1 / 7.0f, c1 / 5.0f));
  return madd<Fma>(s, madd<Fma>(s4, high, low), Convert<F>::from(e));
}

// 2^t: t = n + f with n = round(t), |f| <= 1/2; 2^f = e^g, g = f ln 2, by Taylor to g^7
// (truncation below 6e-9); 2^n from the exponent bits. t is clamped to [-126, 126].
template <bool Fma = false, class F>
GLINT_INLINE F exp2Clamped(F t) {
  using I = typename LaneTraits<F>::I;
  t = select(t < -126.0f, splat<F>(-126.0f), t);
  t = select(t > 126.0f, splat<F>(126.0f), t);
  const F n = (t + 12582912.0f) - 12582912.0f;  // round to nearest (1.5 * 2^23)
  const F g = (t - n) * 0.693147180559945309f;
  const F g2 = g * g, g4 = g2 * g2;
  // (1 + g + g2/2 + g3/6) + g4 (1/24 + g/120 + g2/720 + g3/5040), each half in pairs
  const F low = madd<Fma>(g2, madd<Fma>(g, 1.0f / 6.0f, 0.5f), g + 1.0f);
  const F high = madd<Fma>(g2, madd<Fma>(g, 1.0f / 5040.0f, 1.0f / 720.0f), madd<Fma>(g, 1.0f / 120.0f, 1.0f / 24.0f));
  const F p = madd<Fma>(g4, high, low);
  const I scale = (Convert<I>::from(n) + 127) << 23;
  return p * asFloat<F>(scale);
}

// powUnit(x, y) of lighting_model.cpp: x^0 = 1, also for x = 0; 0 for x <= 0 (or NaN).
template <bool Fma = false, class F>
GLINT_INLINE F powUnit(F x, float y) {
  if (y == 0.0f) return splat<F>(1.0f);
  const auto positive = x > 0.0f;
  const F safe = select(positive, x, splat<F>(1.0f));
  return select(positive, exp2Clamped<Fma>(y * log2Positive<Fma>(safe)), splat<F>(0.0f));
}

template <class F>
GLINT_INLINE F clamp01(F c) {  // glm::clamp(c, 0, 1) = min(max(c, 0), 1) with glm's comparisons
  c = select(c < 0.0f, splat<F>(0.0f), c);
  return select(1.0f < c, splat<F>(1.0f), c);
}

// The colour sum and alpha of shade() + combine() (or the two colours apart, secondaryOut).
template <class F, class Out>
GLINT_INLINE void storeLit(const V3<F>& primary, const V3<F>& secondary, Out& out, int lane0,
                           std::type_identity_t<Out*> secondaryOut) {
  if (secondaryOut) {  // the two colours apart, each clamped: the caller textures, then sums
    store(out.r + lane0, clamp01(primary.x));
    store(out.g + lane0, clamp01(primary.y));
    store(out.b + lane0, clamp01(primary.z));
    store(secondaryOut->r + lane0, clamp01(secondary.x));
    store(secondaryOut->g + lane0, clamp01(secondary.y));
    store(secondaryOut->b + lane0, clamp01(secondary.z));
    store(secondaryOut->a + lane0, splat<F>(0.0f));
  } else {
    // combine(): clamp01(clamp01(primary) + clamp01(secondary)), alpha the material's.
    store(out.r + lane0, clamp01(clamp01(primary.x) + clamp01(secondary.x)));
    store(out.g + lane0, clamp01(clamp01(primary.y) + clamp01(secondary.y)));
    store(out.b + lane0, clamp01(clamp01(primary.z) + clamp01(secondary.z)));
  }
}

template <class F>
GLINT_INLINE F max0(F x) {  // std::max(x, 0.0f) = (x < 0) ? 0 : x
  return select(x < 0.0f, splat<F>(0.0f), x);
}

template <bool Fma = false, class F>
GLINT_INLINE F rangeWindow(F dist, float range) {  // rangeWindow() of lighting.h
  const F x = Fma ? dist * (1.0f / range) : dist / range, x2 = x * x, t = 1.0f - x2 * x2;
  return select(t > 0.0f, t * t, splat<F>(0.0f));
}
template <class F>
GLINT_INLINE bool allZero(F x);
template <class V>
GLINT_INLINE bool allZero(P2<V> x) {
  return allZero(x.a) && allZero(x.b);
}
template <class F>
GLINT_INLINE bool allZero(F x) {
  using I = typename LaneTraits<F>::I;
  const I z = x == 0.0f;
  for (int i = 0; i < LaneTraits<F>::n; ++i)
    if (!z[i]) return false;
  return true;
}

// Cook-Torrance GGX: shadeGgx() of lighting_model.cpp statement by statement, with its `continue`s
// per lane turned into selects. Colour material (col not null): each lane's base colour is its
// colour (rgb and alpha), and what derives from it is derived per lane as setGgxBaseColor does.
// In and Out: SurfaceBatch and ColorBatch, or (the AVX-512 path's pairs) SurfaceLanes and
// ColorLanes of 2 kBatch.
template <class F, bool Fma = false, class In, class Out>
GLINT_INLINE void shadeLanesGgx(const LightingState& state, const PreparedMaterial& m, const In& in, Out& out, int lane0,
                                std::type_identity_t<const Out*> col, std::type_identity_t<Out*> secondaryOut, LightSet set,
                                std::type_identity_t<const Out*> vis) {
  using I = typename LaneTraits<F>::I;
  using V = V3<F>;
  constexpr float kPi = 3.14159265358979323846f;  // glm::pi<float>()
  const bool separate = state.model.colorControl == ColorControl::SeparateSpecular;
  V p, n;
  pointAt<F>(in, lane0, p, n);
  const V v = normalize<Fma>(V{-p.x, -p.y, -p.z});  // shade(): GGX sees along normalize(-pEye)
  V baseColor, f0, primary;
  if (col) {  // setGgxBaseColor per lane
    baseColor = {load<F>(col->r + lane0), load<F>(col->g + lane0), load<F>(col->b + lane0)};
    const float f0Base = 0.04f * (1.0f - m.metallic);
    f0 = {f0Base + baseColor.x * m.metallic, f0Base + baseColor.y * m.metallic, f0Base + baseColor.z * m.metallic};
    primary = {m.emissive.x + m.ambient.x * baseColor.x * m.ao, m.emissive.y + m.ambient.y * baseColor.y * m.ao,
               m.emissive.z + m.ambient.z * baseColor.z * m.ao};
  } else {
    baseColor = splat3<F>(m.baseColor);
    f0 = splat3<F>(m.f0);
    primary = splat3<F>(m.sceneColor);
  }
  V secondary = splat3<F>(glm::vec3(0.0f));
  const F nDotV = max0(dot<Fma>(n, v));
  const float oneMinusK = 1.0f - m.k, oneMinusM = 1.0f - m.metallic;
  const V oneMinusF0{1.0f - f0.x, 1.0f - f0.y, 1.0f - f0.z};
  const F g1V = nDotV / (nDotV * oneMinusK + m.k);

  const std::size_t count = set.size(state.lights.size());
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t i = set[k];
    const EyeLight& l = state.lights[i];
    V L;
    F att = splat<F>(1.0f);
    if (l.directional) {
      L = splat3<F>(l.position);
    } else {
      const F dist = towardLight<Fma>(l, p, L);
      att = 1.0f / (dist * dist);
      if (l.range > 0.0f) {
        const F w = rangeWindow<Fma>(dist, l.range);
        // Out of range in every lane: the light would add radiance * 0 = +0 to sums of
        // non-negative terms, which leaves them as they are; skip the rest of it.
        if (allZero(w)) continue;
        att = att * w;
      }
    }
    I inside = I{} - 1;  // every lane
    F spot = splat<F>(1.0f);
    if (l.spot) {
      const V minusL{-L.x, -L.y, -L.z};
      const F t = dot<Fma>(minusL, splat3<F>(l.spotDirection));
      inside = ~(t < l.cosCutoff);  // scalar: `if (t < cosCutoff) continue`
      spot = powUnit<Fma>(t, l.spotExponent);
    }
    const F nDotL = dot<Fma>(n, L);
    const I add = (nDotL > 0.0f) & inside;  // scalar: `if (!(nDotL > 0)) continue`
    const glm::vec3& lr = m.radiance[i];
    V radiance{lr.x * att * spot, lr.y * att * spot, lr.z * att * spot};
    if (vis)  // a shadow scales the radiance
      radiance = {radiance.x * load<F>(vis[i].r + lane0), radiance.y * load<F>(vis[i].g + lane0), radiance.z * load<F>(vis[i].b + lane0)};
    const V sum{v.x + L.x, v.y + L.y, v.z + L.z};
    const I nonZero = dot<Fma>(sum, sum) > 0.0f;
    const V hn = normalize<Fma>(sum);
    const V h{select(nonZero, hn.x, n.x), select(nonZero, hn.y, n.y), select(nonZero, hn.z, n.z)};
    const F nDotH = max0(dot<Fma>(n, h));
    const F hDotV = max0(dot<Fma>(h, v));
    const F nDotH2 = nDotH * nDotH;
    const F q = nDotH2 * m.a2 + (1.0f - nDotH2);
    const F dTerm = m.a2 / (kPi * q * q);
    const F g = g1V * (nDotL / (nDotL * oneMinusK + m.k));
    const F t = 1.0f - hDotV, t2 = t * t, w = t2 * t2 * t;
    const V f{f0.x + oneMinusF0.x * w, f0.y + oneMinusF0.y * w, f0.z + oneMinusF0.z * w};
    const F dg = dTerm * g;
    const F denom = 4.0f * nDotV * nDotL + 1e-4f;  // kGgxEpsilon
    V specular, diffuse;
    if constexpr (Fma) {  // one division for the three, 1 / pi folded into the constant
      const F dgOverDenom = dg / denom;
      const float scale = oneMinusM * (1.0f / kPi);
      specular = {dgOverDenom * f.x, dgOverDenom * f.y, dgOverDenom * f.z};
      diffuse = {(1.0f - f.x) * scale * baseColor.x, (1.0f - f.y) * scale * baseColor.y, (1.0f - f.z) * scale * baseColor.z};
    } else {
      specular = {dg * f.x / denom, dg * f.y / denom, dg * f.z / denom};
      diffuse = {(1.0f - f.x) * oneMinusM * baseColor.x / kPi, (1.0f - f.y) * oneMinusM * baseColor.y / kPi,
                 (1.0f - f.z) * oneMinusM * baseColor.z / kPi};
    }
    if (separate) {
      primary = {select(add, primary.x + diffuse.x * radiance.x * nDotL, primary.x),
                 select(add, primary.y + diffuse.y * radiance.y * nDotL, primary.y),
                 select(add, primary.z + diffuse.z * radiance.z * nDotL, primary.z)};
      secondary = {select(add, secondary.x + specular.x * radiance.x * nDotL, secondary.x),
                   select(add, secondary.y + specular.y * radiance.y * nDotL, secondary.y),
                   select(add, secondary.z + specular.z * radiance.z * nDotL, secondary.z)};
    } else {
      primary = {select(add, primary.x + (diffuse.x + specular.x) * radiance.x * nDotL, primary.x),
                 select(add, primary.y + (diffuse.y + specular.y) * radiance.y * nDotL, primary.y),
                 select(add, primary.z + (diffuse.z + specular.z) * radiance.z * nDotL, primary.z)};
    }
  }

  storeLit(primary, secondary, out, lane0, secondaryOut);
  if (col) {
    store(out.a + lane0, clamp01(load<F>(col->a + lane0)));
    return;
  }
  const float alpha = m.alpha < 0.0f ? 0.0f : (1.0f < m.alpha ? 1.0f : m.alpha);
  store(out.a + lane0, splat<F>(alpha));
}

// Lanes lane0 .. lane0 + LaneTraits<F>::n - 1 of the batch.
// Colour material (unit and col not null): each lane's material is applyColor()'s base + c * unit,
// m being the base; without, the material is the same for every lane.
template <class F, bool Fma = false, class In, class Out>
GLINT_INLINE void shadeLanes(const LightingState& state, const PreparedMaterial& m, const In& in, Out& out, int lane0,
                             LightSet set, const PreparedMaterial* unit = nullptr,
                             std::type_identity_t<const Out*> col = nullptr, std::type_identity_t<Out*> secondaryOut = nullptr,
                             std::type_identity_t<const Out*> vis = nullptr) {
  using I = typename LaneTraits<F>::I;
  if (m.reflection == Reflection::Ggx) {  // once per batch; colour material's GGX branch is in shadeColor*
    shadeLanesGgx<F, Fma>(state, m, in, out, lane0, nullptr, secondaryOut, set, vis);
    return;
  }
  F cr{}, cg{}, cb{};
  if (unit) {
    cr = load<F>(col->r + lane0);
    cg = load<F>(col->g + lane0);
    cb = load<F>(col->b + lane0);
  }
  // base + c * u per lane (applyColor), or the splat of base.
  auto term = [&](const glm::vec3& b, const glm::vec3& u) -> V3<F> {
    if (!unit) return splat3<F>(b);
    return {b.x + cr * u.x, b.y + cg * u.y, b.z + cb * u.z};
  };
  const bool separate = state.model.colorControl == ColorControl::SeparateSpecular;
  using V = V3<F>;
  V p, n;
  pointAt<F>(in, lane0, p, n);
  // V: normalize(-pEye) for the local viewer, else (0, 0, 1).
  const V v = state.model.localViewer ? normalize<Fma>(V{-p.x, -p.y, -p.z}) : splat3<F>(glm::vec3(0.0f, 0.0f, 1.0f));
  V primary = term(m.sceneColor, unit ? unit->sceneColor : glm::vec3(0.0f));
  V secondary = splat3<F>(glm::vec3(0.0f));

  // The lights in groups of kGroup: first what each light needs before its x^y, then the powers
  // of the group (independent of each other, so they overlap in the pipeline instead of each
  // waiting for the light before it), then the sums, light by light in their order as before.
  constexpr int kGroup = 4;
  struct Partial {
    I inside, lit;
    F attSpot, base;
    V c, cLit, prodSpecular, lv;
    bool spot;  // a spot light: `inside` may exclude lanes (else it is every lane, and not selected on)
  };
  const std::size_t count = set.size(state.lights.size());
  for (std::size_t k0 = 0; k0 < count; k0 += kGroup) {
    Partial part[kGroup];
    int used = 0;
    for (std::size_t k = k0; k < std::min(count, k0 + kGroup); ++k) {
      const std::size_t i = set[k];
      const EyeLight& l = state.lights[i];
      const LightProducts& prod = m.products[i];
      static const LightProducts kZero{glm::vec3(0.0f), glm::vec3(0.0f), glm::vec3(0.0f)};
      const LightProducts& uprod = unit ? unit->products[i] : kZero;
      const V prodDiffuse = term(prod.diffuse, uprod.diffuse);
      V L;
      F attSpot = splat<F>(1.0f);
      if (l.directional) {
        L = splat3<F>(l.position);
      } else {
        const F dist = towardLight<Fma>(l, p, L);
        if (l.attenuated)  // eq. 2.2
          attSpot = 1.0f / ((l.attenuation.x + l.attenuation.y * dist) + (l.attenuation.z * dist) * dist);
        if (l.range > 0.0f) {  // Light::range
          const F w = rangeWindow<Fma>(dist, l.range);
          // Out of range in every lane: the light would add attSpot * c = +0 (c >= 0) to sums of
          // non-negative terms, which leaves them as they are; skip the rest of it.
          if (allZero(w)) continue;
          attSpot = attSpot * w;
        }
      }
      Partial& q = part[used++];
      q.prodSpecular = term(prod.specular, uprod.specular);
      q.inside = I{} - 1;  // every lane
      q.spot = l.spot;
      if (l.spot) {  // eq. 2.3; lanes outside the cone get nothing from this light
        const V minusL{-L.x, -L.y, -L.z};
        const F t = dot<Fma>(minusL, splat3<F>(l.spotDirection));
        q.inside = ~(t < l.cosCutoff);  // scalar: `if (t < cosCutoff) continue`
        attSpot = attSpot * powUnit<Fma>(t, l.spotExponent);
      }
      q.attSpot = attSpot;
      q.c = term(prod.ambient, uprod.ambient);
      const F nDotL = dot<Fma>(n, L);
      q.lit = nDotL > 0.0f;  // f_i
      // A shadowed light keeps its ambient term: shade()'s vis * (n.L d) and vis * (power s), lane by
      // lane (where vis is 0 they add +0, as shade() adds nothing).
      if (vis) q.lv = {load<F>(vis[i].r + lane0), load<F>(vis[i].g + lane0), load<F>(vis[i].b + lane0)};
      const V& c = q.c;
      const V& lv = q.lv;
      q.cLit = vis ? V{c.x + lv.x * (nDotL * prodDiffuse.x), c.y + lv.y * (nDotL * prodDiffuse.y), c.z + lv.z * (nDotL * prodDiffuse.z)}
                   : V{c.x + nDotL * prodDiffuse.x, c.y + nDotL * prodDiffuse.y, c.z + nDotL * prodDiffuse.z};
      F base;
      if (m.reflection == Reflection::BlinnPhong) {
        V h;
        if (l.directional && !state.model.localViewer)
          h = splat3<F>(l.halfInfinite);
        else if (!state.model.localViewer)  // V = (0, 0, 1): L + V without adding the zeros
          h = normalize<Fma>(V{L.x, L.y, L.z + 1.0f});
        else
          h = normalize<Fma>(V{L.x + v.x, L.y + v.y, L.z + v.z});
        base = dot<Fma>(n, h);
      } else {
        const F twoNDotL = 2.0f * nDotL;
        const V r{twoNDotL * n.x - L.x, twoNDotL * n.y - L.y, twoNDotL * n.z - L.z};
        base = dot<Fma>(r, v);
      }
      q.base = base;  // powUnit gives base <= 0 (or NaN) what shade()'s max(base, 0) does
    }
    F power[kGroup];
    for (int g = 0; g < used; ++g) power[g] = powUnit<Fma>(part[g].base, m.shininess);
    for (int g = 0; g < used; ++g) {
      const Partial& q = part[g];
      V spec{power[g] * q.prodSpecular.x, power[g] * q.prodSpecular.y, power[g] * q.prodSpecular.z};
      if (vis) spec = {q.lv.x * spec.x, q.lv.y * spec.y, q.lv.z * spec.z};
      V cLit = q.cLit;
      if (separate) {
        const I add = q.spot ? q.lit & q.inside : q.lit;
        secondary = {select(add, secondary.x + q.attSpot * spec.x, secondary.x),
                     select(add, secondary.y + q.attSpot * spec.y, secondary.y),
                     select(add, secondary.z + q.attSpot * spec.z, secondary.z)};
      } else {
        cLit = {cLit.x + spec.x, cLit.y + spec.y, cLit.z + spec.z};
      }
      const V c{select(q.lit, cLit.x, q.c.x), select(q.lit, cLit.y, q.c.y), select(q.lit, cLit.z, q.c.z)};
      const V sum{madd<Fma>(q.attSpot, c.x, primary.x), madd<Fma>(q.attSpot, c.y, primary.y), madd<Fma>(q.attSpot, c.z, primary.z)};
      primary = q.spot ? V{select(q.inside, sum.x, primary.x), select(q.inside, sum.y, primary.y), select(q.inside, sum.z, primary.z)} : sum;
    }
  }

  storeLit(primary, secondary, out, lane0, secondaryOut);
  if (unit) {
    const F alpha = m.alpha + load<F>(col->a + lane0) * unit->alpha;
    store(out.a + lane0, clamp01(alpha));
    return;
  }
  const float alpha = m.alpha < 0.0f ? 0.0f : (1.0f < m.alpha ? 1.0f : m.alpha);
  store(out.a + lane0, splat<F>(alpha));
}

}  // namespace

namespace {

// One entry per instruction set: F the lane type, Fma whether multiply-adds fuse. The AVX2
// entries are compiled for AVX2 (and FMA) alone and only called where the CPU has them.
template <class F, bool Fma>
GLINT_INLINE void litLanes(const LightingState& state, const PreparedMaterial& m, const SurfaceBatch& in, ColorBatch& out,
                           ColorBatch* secondary, LightSet set, const ColorBatch* vis) {
  if constexpr (LaneTraits<F>::n == kBatch) {
    shadeLanes<F, Fma>(state, m, in, out, 0, set, nullptr, nullptr, secondary, vis);
  } else {
    for (int lane0 = 0; lane0 < in.lanes; lane0 += LaneTraits<F>::n)
      shadeLanes<F, Fma>(state, m, in, out, lane0, set, nullptr, nullptr, secondary, vis);
  }
}
template <class F, bool Fma>
GLINT_INLINE void colorLanes(const LightingState& state, const ColorMaterialTerms& t, const SurfaceBatch& in,
                             const ColorBatch& colors, ColorBatch& out, ColorBatch* secondary, LightSet set,
                             const ColorBatch* vis) {
  for (int lane0 = 0; lane0 < in.lanes; lane0 += LaneTraits<F>::n) {
    if (t.base.reflection == Reflection::Ggx)
      shadeLanesGgx<F, Fma>(state, t.base, in, out, lane0, t.ggxTracksBaseColor ? &colors : nullptr, secondary, set, vis);
    else
      shadeLanes<F, Fma>(state, t.base, in, out, lane0, set, &t.unit, &colors, secondary, vis);
  }
}

void litSse2(const LightingState& state, const PreparedMaterial& m, const SurfaceBatch& in, ColorBatch& out,
             ColorBatch* secondary, LightSet set, const ColorBatch* vis) {
  litLanes<F4, false>(state, m, in, out, secondary, set, vis);
}
__attribute__((target("avx2"))) void litAvx2(const LightingState& state, const PreparedMaterial& m, const SurfaceBatch& in,
                                             ColorBatch& out, ColorBatch* secondary, LightSet set, const ColorBatch* vis) {
  litLanes<F8, false>(state, m, in, out, secondary, set, vis);
}
__attribute__((target("avx2,fma"))) void litAvx2Fma(const LightingState& state, const PreparedMaterial& m,
                                                    const SurfaceBatch& in, ColorBatch& out, ColorBatch* secondary,
                                                    LightSet set, const ColorBatch* vis) {
  litLanes<F8, true>(state, m, in, out, secondary, set, vis);
}
#define GLINT_AVX512 __attribute__((target("avx512f,avx512vl,avx512dq,avx512bw,fma")))
GLINT_AVX512 void litAvx512(const LightingState& state, const PreparedMaterial& m, const SurfaceBatch& in,
                            ColorBatch& out, ColorBatch* secondary, LightSet set, const ColorBatch* vis) {
  litLanes<F16, true>(state, m, in, out, secondary, set, vis);
}
// litLanes' colours encoded in the same function: `out` never leaves the registers.
template <class F, bool Fma>
GLINT_INLINE void litLinear8Lanes(const LightingState& state, const PreparedMaterial& m, const SurfaceBatch& in, float exposure,
                                  std::uint32_t* words, LightSet set, const ColorBatch* vis) {
  ColorBatch out;
  litLanes<F, Fma>(state, m, in, out, nullptr, set, vis);
  encodeLinear8<kBatch>(out.r, out.g, out.b, out.a, exposure, words);
}
void litLinear8Sse2(const LightingState& state, const PreparedMaterial& m, const SurfaceBatch& in, float exposure,
                    std::uint32_t* words, LightSet set, const ColorBatch* vis) {
  litLinear8Lanes<F4, false>(state, m, in, exposure, words, set, vis);
}
__attribute__((target("avx2"))) void litLinear8Avx2(const LightingState& state, const PreparedMaterial& m, const SurfaceBatch& in,
                                                    float exposure, std::uint32_t* words, LightSet set, const ColorBatch* vis) {
  litLinear8Lanes<F8, false>(state, m, in, exposure, words, set, vis);
}
__attribute__((target("avx2,fma"))) void litLinear8Avx2Fma(const LightingState& state, const PreparedMaterial& m,
                                                           const SurfaceBatch& in, float exposure, std::uint32_t* words,
                                                           LightSet set, const ColorBatch* vis) {
  litLinear8Lanes<F8, true>(state, m, in, exposure, words, set, vis);
}
GLINT_AVX512 void litLinear8Avx512(const LightingState& state, const PreparedMaterial& m, const SurfaceBatch& in, float exposure,
                                   std::uint32_t* words, LightSet set, const ColorBatch* vis) {
  litLinear8Lanes<F16, true>(state, m, in, exposure, words, set, vis);
}
template <class In>
GLINT_AVX512 void litLinear8x2Avx512(const LightingState& state, const PreparedMaterial& m, const In& in, float exposure,
                                     std::uint32_t* words, LightSet set) {
  ColorLanes<2 * kBatch> out;  // in registers
  shadeLanes<F16x2, true>(state, m, in, out, 0, set);
  encodeLinear8<2 * kBatch>(out.r, out.g, out.b, out.a, exposure, words);
}
void colorSse2(const LightingState& state, const ColorMaterialTerms& t, const SurfaceBatch& in, const ColorBatch& colors,
               ColorBatch& out, ColorBatch* secondary, LightSet set, const ColorBatch* vis) {
  colorLanes<F4, false>(state, t, in, colors, out, secondary, set, vis);
}
__attribute__((target("avx2"))) void colorAvx2(const LightingState& state, const ColorMaterialTerms& t,
                                               const SurfaceBatch& in, const ColorBatch& colors, ColorBatch& out,
                                               ColorBatch* secondary, LightSet set, const ColorBatch* vis) {
  colorLanes<F8, false>(state, t, in, colors, out, secondary, set, vis);
}
__attribute__((target("avx2,fma"))) void colorAvx2Fma(const LightingState& state, const ColorMaterialTerms& t,
                                                      const SurfaceBatch& in, const ColorBatch& colors, ColorBatch& out,
                                                      ColorBatch* secondary, LightSet set, const ColorBatch* vis) {
  colorLanes<F8, true>(state, t, in, colors, out, secondary, set, vis);
}

GLINT_AVX512 void colorAvx512(const LightingState& state, const ColorMaterialTerms& t, const SurfaceBatch& in,
                              const ColorBatch& colors, ColorBatch& out, ColorBatch* secondary, LightSet set,
                              const ColorBatch* vis) {
  colorLanes<F16, true>(state, t, in, colors, out, secondary, set, vis);
}

// x^y for a batch (vectors pass by value only inside the templates, which clang requires of
// functions that differ in their target features).
template <class F, bool Fma>
GLINT_INLINE void powLanes(const float* x, float y, float* out) {
  for (int i = 0; i < kBatch; i += LaneTraits<F>::n) store(out + i, powUnit<Fma>(load<F>(x + i), y));
}
GLINT_AVX512 void powAvx512(const float* x, float y, float* out) { powLanes<F16, true>(x, y, out); }
__attribute__((target("avx2,fma"))) void powAvx2Fma(const float* x, float y, float* out) { powLanes<F8, true>(x, y, out); }
__attribute__((target("avx2"))) void powAvx2(const float* x, float y, float* out) { powLanes<F8, false>(x, y, out); }
void powSse2(const float* x, float y, float* out) { powLanes<F4, false>(x, y, out); }

std::atomic<int> gSimd{-1};  // SimdPath, or -1 before the first use

}  // namespace

bool simdSupported(SimdPath path) {
  switch (path) {
    case SimdPath::Sse2: return true;  // x86-64's baseline
    case SimdPath::Avx2: return __builtin_cpu_supports("avx2");
    case SimdPath::Avx2Fma: return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case SimdPath::Avx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
             __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("fma");
  }
  return false;
}

SimdPath bestSimd() {
  for (SimdPath p : {SimdPath::Avx512, SimdPath::Avx2Fma, SimdPath::Avx2})
    if (simdSupported(p)) return p;
  return SimdPath::Sse2;
}

SimdPath simdPath() {
  int p = gSimd.load(std::memory_order_relaxed);
  if (p < 0) {
    p = int(bestSimd());
    gSimd.store(p, std::memory_order_relaxed);
  }
  return SimdPath(p);
}

void setSimdPath(SimdPath path) {
  if (!simdSupported(path))
    throw Error("", "--simd", std::string("this CPU has no ") + simdName(path) + " (its best is " + simdName(bestSimd()) + ")");
  gSimd.store(int(path), std::memory_order_relaxed);
}

const char* simdName(SimdPath path) {
  switch (path) {
    case SimdPath::Sse2: return "sse2";
    case SimdPath::Avx2: return "avx2";
    case SimdPath::Avx2Fma: return "avx2-fma";
    case SimdPath::Avx512: return "avx512";
  }
  return "?";
}

std::optional<SimdPath> parseSimd(std::string_view name) {
  for (SimdPath p : kSimdPaths)
    if (name == simdName(p)) return p;
  return std::nullopt;
}

void detail::powBatch(SimdPath path, const float* x, float y, float* out) {
  switch (path) {
    case SimdPath::Avx512: return powAvx512(x, y, out);
    case SimdPath::Avx2Fma: return powAvx2Fma(x, y, out);
    case SimdPath::Avx2: return powAvx2(x, y, out);
    case SimdPath::Sse2: return powSse2(x, y, out);
  }
}

void detail::shadeBatchOn(SimdPath path, const LightingState& state, const PreparedMaterial& m, const SurfaceBatch& in,
                          ColorBatch& out, ColorBatch* secondary, LightSet set, const ColorBatch* vis) {
  switch (path) {
    case SimdPath::Avx512: return litAvx512(state, m, in, out, secondary, set, vis);
    case SimdPath::Avx2Fma: return litAvx2Fma(state, m, in, out, secondary, set, vis);
    case SimdPath::Avx2: return litAvx2(state, m, in, out, secondary, set, vis);
    case SimdPath::Sse2: return litSse2(state, m, in, out, secondary, set, vis);
  }
}

// Toon shading (Reflection::Toon) lane by lane through the scalar shade(): its steps make the
// vector path's last bits matter no more than the scalar one's, and it is a teaching model.
static void shadeScalarLanes(const LightingState& state, const PreparedMaterial& m, const SurfaceBatch& in, int lane,
                             ColorBatch& out, ColorBatch* secondary, LightSet set, const ColorBatch* vis) {
  thread_local std::vector<glm::vec3> laneVis;
  if (vis) {
    laneVis.resize(state.lights.size());
    for (std::size_t i = 0; i < laneVis.size(); ++i) laneVis[i] = glm::vec3(vis[i].r[lane], vis[i].g[lane], vis[i].b[lane]);
  }
  const LitColor c = shade(state, m, glm::vec3(in.px[lane], in.py[lane], in.pz[lane]), glm::vec3(in.nx[lane], in.ny[lane], in.nz[lane]),
                           vis ? std::span<const glm::vec3>(laneVis) : std::span<const glm::vec3>(), set);
  const glm::vec4 p = secondary ? c.primary : combine(c);
  out.r[lane] = p.r, out.g[lane] = p.g, out.b[lane] = p.b, out.a[lane] = p.a;
  if (secondary) secondary->r[lane] = c.secondary.r, secondary->g[lane] = c.secondary.g, secondary->b[lane] = c.secondary.b, secondary->a[lane] = 0.0f;
}

void shadeBatch(const LightingState& state, const PreparedMaterial& m, const SurfaceBatch& in, ColorBatch& out,
                ColorBatch* secondary, LightSet set, const ColorBatch* vis) {
  if (m.reflection == Reflection::Toon) {
    for (int j = 0; j < in.lanes; ++j) shadeScalarLanes(state, m, in, j, out, secondary, set, vis);
    return;
  }
  detail::shadeBatchOn(simdPath(), state, m, in, out, secondary, set, vis);
}

void shadeBatchLinear8(const LightingState& state, const PreparedMaterial& m, const SurfaceBatch& in, float exposure,
                       std::uint32_t* words, LightSet set, const ColorBatch* vis) {
  if (m.reflection == Reflection::Toon) {
    ColorBatch out{};  // the lanes past in.lanes stay 0
    shadeBatch(state, m, in, out, nullptr, set, vis);
    encodeLinear8<kBatch>(out.r, out.g, out.b, out.a, exposure, words);
    return;
  }
  switch (simdPath()) {
    case SimdPath::Avx512: return litLinear8Avx512(state, m, in, exposure, words, set, vis);
    case SimdPath::Avx2Fma: return litLinear8Avx2Fma(state, m, in, exposure, words, set, vis);
    case SimdPath::Avx2: return litLinear8Avx2(state, m, in, exposure, words, set, vis);
    case SimdPath::Sse2: return litLinear8Sse2(state, m, in, exposure, words, set, vis);
  }
}

// Whether shadeBatchLinear8x2 lights its two halves in one interleaved pass: on AVX-512, for
// every reflection but toon (which is lit lane by lane, one half after the other).
static bool interleavesPairs(const PreparedMaterial& m) {
  return simdPath() == SimdPath::Avx512 && m.reflection != Reflection::Toon;
}

void shadeBatchLinear8x2(const LightingState& state, const PreparedMaterial& m, const SurfaceBatch2& in, float exposure,
                         std::uint32_t* words, LightSet set) {
  if (interleavesPairs(m)) return litLinear8x2Avx512(state, m, in, exposure, words, set);
  for (int half = 0; half < 2; ++half) {  // elsewhere: each half on its own
    SurfaceBatch h;
    const int j0 = half * kBatch;
    std::memcpy(h.px, in.px + j0, sizeof h.px), std::memcpy(h.py, in.py + j0, sizeof h.py), std::memcpy(h.pz, in.pz + j0, sizeof h.pz);
    std::memcpy(h.nx, in.nx + j0, sizeof h.nx), std::memcpy(h.ny, in.ny + j0, sizeof h.ny), std::memcpy(h.nz, in.nz + j0, sizeof h.nz);
    h.lanes = std::max(0, std::min(kBatch, in.lanes - j0));
    if (h.lanes == 0) h.lanes = kBatch;  // a half past the lanes in use: lit as whole, never stored
    shadeBatchLinear8(state, m, h, exposure, words + j0, set);
  }
}

void shadeBatchLinear8x2(const LightingState& state, const PreparedMaterial& m, const PerspectiveLanes& in, float exposure,
                         std::uint32_t* words, LightSet set) {
  if (interleavesPairs(m)) return litLinear8x2Avx512(state, m, in, exposure, words, set);
  SurfaceBatch2 points;
  perspectiveDivide(in, 0, points);
  points.lanes = in.lanes;
  shadeBatchLinear8x2(state, m, points, exposure, words, set);
}

namespace {
template <int N>
GLINT_INLINE void divideLanes(const PerspectiveLanes& in, int lane0, SurfaceLanes<N>& out) {
  V3<F16> p, n;
  for (int j = 0; j < N; j += kBatch) {
    pointAt<F16>(in, lane0 + j, p, n);
    store(out.px + j, p.x), store(out.py + j, p.y), store(out.pz + j, p.z);
    store(out.nx + j, n.x), store(out.ny + j, n.y), store(out.nz + j, n.z);
  }
}
// Whole registers where the CPU has them; the bits do not depend on the clone.
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void divide16(const PerspectiveLanes& in, int lane0,
                                                                               SurfaceBatch& out) {
  divideLanes(in, lane0, out);
}
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void divide32(const PerspectiveLanes& in, int lane0,
                                                                               SurfaceBatch2& out) {
  divideLanes(in, lane0, out);
}
}  // namespace

void perspectiveDivide(const PerspectiveLanes& in, int lane0, SurfaceBatch& out) {
  divide16(in, lane0, out);
}
void perspectiveDivide(const PerspectiveLanes& in, int lane0, SurfaceBatch2& out) {
  divide32(in, lane0, out);
}

void shadeBatch(const LightingState& state, const ColorMaterialTerms& terms, const SurfaceBatch& in,
                const ColorBatch& colors, ColorBatch& out, ColorBatch* secondary, LightSet set, const ColorBatch* vis) {
  if (terms.base.reflection == Reflection::Toon) {
    thread_local PreparedMaterial m;
    for (int j = 0; j < in.lanes; ++j) {
      applyColor(terms, glm::vec4(colors.r[j], colors.g[j], colors.b[j], colors.a[j]), m);
      shadeScalarLanes(state, m, in, j, out, secondary, set, vis);
    }
    return;
  }
  switch (simdPath()) {
    case SimdPath::Avx512: return colorAvx512(state, terms, in, colors, out, secondary, set, vis);
    case SimdPath::Avx2Fma: return colorAvx2Fma(state, terms, in, colors, out, secondary, set, vis);
    case SimdPath::Avx2: return colorAvx2(state, terms, in, colors, out, secondary, set, vis);
    case SimdPath::Sse2: return colorSse2(state, terms, in, colors, out, secondary, set, vis);
  }
}

}  // namespace glint
