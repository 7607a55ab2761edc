// shadeBatch against shade() + combine(), lane by lane, over random surface points and every
// branch of the equation: directional, positional, attenuated and spot lights, Blinn-Phong and
// Phong reflection, local and infinite viewer, single colour and separate specular, shininess 0.
#include "shading/lighting_batch.h"
#include "simd_guard.h"

#include <glint/film.h>

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

namespace glint {
namespace {

LightingState randomState(std::mt19937& rng, bool localViewer, Reflection reflection, bool separate) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), pos(0.0f, 1.0f);
  LightingState s;
  s.model.localViewer = localViewer;
  s.model.colorControl = separate ? ColorControl::SeparateSpecular : ColorControl::Single;
  s.model.ambient = {0.2f, 0.15f, 0.1f, 1.0f};
  s.reflection = reflection;
  for (int i = 0; i < 6; ++i) {
    Light l;
    const bool directional = i % 2 == 0;
    l.position = {3 * u(rng), 3 * u(rng), 2 + 3 * pos(rng), directional ? 0.0f : 1.0f};
    l.ambient = {0.1f * pos(rng), 0.1f * pos(rng), 0.1f * pos(rng), 1.0f};
    l.diffuse = {pos(rng), pos(rng), pos(rng), 1.0f};
    l.specular = {pos(rng), pos(rng), pos(rng), 1.0f};
    if (i >= 2) {  // spots, some with an exponent of 0 (a hard edge)
      l.spotCutoff = 20.0f + 60.0f * pos(rng);
      l.spotExponent = i == 3 ? 0.0f : 50.0f * pos(rng);
      l.spotDirection = {u(rng), u(rng), -2.0f};
    }
    if (!directional) l.attenuation = {1.0f, 0.2f * pos(rng), 0.1f * pos(rng)};
    s.lights.push_back(resolveLight(l, glm::mat4(1.0f)));
  }
  return s;
}

// Eight random surface points facing the eye more or less, with colours (alpha 1) and each light's
// visibility per lane: shadowed, lit, a PCF fraction or coloured; for the batch and for shade().
struct RandomLanes {
  SurfaceBatch in;
  ColorBatch colors;
  std::vector<ColorBatch> vis;
  glm::vec3 p[kBatch], n[kBatch];
  std::vector<glm::vec3> laneVis[kBatch];
};
RandomLanes randomLanes(std::mt19937& rng, std::size_t lights) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), pos(0.0f, 1.0f);
  RandomLanes r;
  r.vis.resize(lights);
  for (int j = 0; j < kBatch; ++j) {
    r.p[j] = {2 * u(rng), 2 * u(rng), -3 - 2 * pos(rng)};
    r.n[j] = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + glm::vec3(0, 0, 0.5f));
    r.in.px[j] = r.p[j].x, r.in.py[j] = r.p[j].y, r.in.pz[j] = r.p[j].z;
    r.in.nx[j] = r.n[j].x, r.in.ny[j] = r.n[j].y, r.in.nz[j] = r.n[j].z;
    r.colors.r[j] = pos(rng), r.colors.g[j] = pos(rng), r.colors.b[j] = pos(rng), r.colors.a[j] = 1.0f;
    for (std::size_t i = 0; i < lights; ++i) {
      const int kind = int(4 * pos(rng));
      const glm::vec3 v = kind == 0 ? glm::vec3(0.0f) : kind == 1 ? glm::vec3(1.0f) : kind == 2 ? glm::vec3(pos(rng)) : glm::vec3(pos(rng), pos(rng), pos(rng));
      r.vis[i].r[j] = v.r, r.vis[i].g[j] = v.g, r.vis[i].b[j] = v.b;
      r.laneVis[j].push_back(v);
    }
  }
  return r;
}

TEST(LightingBatch, EveryLaneIsShadeOfItsPoint) {
  const ScopedSimd exact(SimdPath::Sse2);  // the exact path (AVX2 gives its bits)
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), pos(0.0f, 1.0f);
  int compared = 0;
  float worst = 0.0f;
  for (int config = 0; config < 16; ++config) {
    const LightingState state =
        randomState(rng, config & 1, (config & 2) ? Reflection::Phong : Reflection::BlinnPhong, config & 4);
    Material m;
    m.ambient = {pos(rng), pos(rng), pos(rng), 1.0f};
    m.diffuse = {pos(rng), pos(rng), pos(rng), pos(rng)};
    m.specular = {pos(rng), pos(rng), pos(rng), 1.0f};
    m.emission = {0.1f * pos(rng), 0.0f, 0.1f * pos(rng), 1.0f};
    m.shininess = (config & 8) ? 0.0f : 128.0f * pos(rng);
    const PreparedMaterial pm = prepareMaterial(state, m);
    for (int batch = 0; batch < 200; ++batch) {
      SurfaceBatch in;
      glm::vec3 p[kBatch], n[kBatch];
      for (int j = 0; j < kBatch; ++j) {
        p[j] = {2 * u(rng), 2 * u(rng), -3 - 2 * pos(rng)};
        n[j] = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + glm::vec3(0, 0, 0.3f));
        if (batch == 0 && j == 0) n[j] = glm::vec3(0.0f);  // a zero normal: ambient and emission only
        in.px[j] = p[j].x, in.py[j] = p[j].y, in.pz[j] = p[j].z;
        in.nx[j] = n[j].x, in.ny[j] = n[j].y, in.nz[j] = n[j].z;
      }
      ColorBatch out;
      shadeBatch(state, pm, in, out);
      // Both paths, the same bits: an image does not depend on the CPU it was rendered on.
      ColorBatch sse2;
      detail::shadeBatchOn(SimdPath::Sse2, state, pm, in, sse2);
      ASSERT_EQ(std::memcmp(&sse2, &out, sizeof out), 0) << "config " << config << " batch " << batch;
      if (simdSupported(SimdPath::Avx2)) {
        ColorBatch avx2;
        detail::shadeBatchOn(SimdPath::Avx2, state, pm, in, avx2);
        ASSERT_EQ(std::memcmp(&avx2, &out, sizeof out), 0) << "config " << config << " batch " << batch;
      }
      for (int j = 0; j < kBatch; ++j) {
        const glm::vec4 want = combine(shade(state, pm, p[j], n[j]));
        const glm::vec4 got{out.r[j], out.g[j], out.b[j], out.a[j]};
        for (int k = 0; k < 4; ++k) {
          const float d = std::abs(got[k] - want[k]);
          worst = std::max(worst, d);
          ASSERT_LE(d, 2e-6f) << "config " << config << " batch " << batch << " lane " << j << " channel " << k
                              << ": batch " << got[k] << ", shade() " << want[k];
        }
        ++compared;
      }
    }
  }
  std::printf("[ batch    ] %d points, worst difference from shade() %.3g\n", compared, double(worst));
}

// Shadowed lanes: each lane's per-light visibility (0, 1 and fractions, RGB apart) as shade()'s
// `visibility`, for Blinn-Phong, Phong and GGX, single colour and separate specular (apart, as
// texturing asks), with colour material; the SSE2 halves and AVX2 the same bits.
TEST(LightingBatch, VisibilityPerLaneIsShadeWithItsVisibility) {
  const ScopedSimd exact(SimdPath::Sse2);  // the exact path (AVX2 gives its bits)
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), pos(0.0f, 1.0f);
  int compared = 0;
  for (int config = 0; config < 12; ++config) {
    const Reflection r = config % 3 == 0 ? Reflection::BlinnPhong : config % 3 == 1 ? Reflection::Phong : Reflection::Ggx;
    const LightingState state = randomState(rng, config & 4, r, config & 8);
    Material m;
    m.ambient = {pos(rng), pos(rng), pos(rng), 1.0f};
    m.diffuse = {pos(rng), pos(rng), pos(rng), 1.0f};
    m.specular = {pos(rng), pos(rng), pos(rng), 1.0f};
    m.shininess = 40.0f * pos(rng);
    m.reflection = r;
    const PreparedMaterial pm = prepareMaterial(state, m);
    const ColorMaterialTerms terms = prepareColorMaterial(state, m, ColorMaterialMode::AmbientAndDiffuse);
    for (int batch = 0; batch < 100; ++batch) {
      const RandomLanes lanes = randomLanes(rng, state.lights.size());
      const SurfaceBatch& in = lanes.in;
      const ColorBatch& colors = lanes.colors;
      const std::vector<ColorBatch>& vis = lanes.vis;
      const glm::vec3* p = lanes.p;
      const glm::vec3* n = lanes.n;
      const std::vector<glm::vec3>* laneVis = lanes.laneVis;
      for (bool split : {false, true})
        for (bool colour : {false, true}) {
          ColorBatch out, sec;
          if (colour)
            shadeBatch(state, terms, in, colors, out, split ? &sec : nullptr, {}, vis.data());
          else
            shadeBatch(state, pm, in, out, split ? &sec : nullptr, {}, vis.data());
          PreparedMaterial lit;
          for (int j = 0; j < kBatch; ++j) {
            if (colour) applyColor(terms, glm::vec4(colors.r[j], colors.g[j], colors.b[j], colors.a[j]), lit);
            const LitColor c = shade(state, colour ? lit : pm, p[j], n[j], laneVis[j]);
            const glm::vec4 want = split ? c.primary : combine(c);
            const glm::vec4 got{out.r[j], out.g[j], out.b[j], out.a[j]};
            for (int k = 0; k < 4; ++k)
              ASSERT_NEAR(got[k], want[k], 2e-6f) << "config " << config << " batch " << batch << " lane " << j << " channel " << k;
            if (split) {
              for (int k = 0; k < 3; ++k)
                ASSERT_NEAR((&sec.r[0])[k * kBatch + j], c.secondary[k], 2e-6f) << "secondary, config " << config << " lane " << j;
            }
            ++compared;
          }
        }
      // Every light fully visible is the unshadowed batch, bit for bit.
      std::vector<ColorBatch> ones(state.lights.size());
      for (ColorBatch& o : ones)
        for (int j = 0; j < kBatch; ++j) o.r[j] = o.g[j] = o.b[j] = 1.0f;
      ColorBatch a, b;
      shadeBatch(state, pm, in, a);
      shadeBatch(state, pm, in, b, nullptr, {}, ones.data());
      ASSERT_EQ(std::memcmp(&a, &b, sizeof a), 0) << "config " << config;
    }
  }
  EXPECT_EQ(compared, 12 * 100 * 4 * kBatch);
}

// x^y as the lanes compute it, on every path this CPU has, against std::pow in double over x in
// (0, 1] (logarithmically spaced down to 1e-30, and the neighbours of 1) and the exponents of
// lighting (specular up to 128, fractional spot exponents). The error grows with |t| = |y log2 x|
// (a relative error of log2 x becomes an absolute one of t, hence a relative one of 2^t):
// |x^y - pow| <= (3e-7 + 1.2e-7 |t|) pow; at t = -8 (1/256 and less, a level of 8 bits) that is
// 1.3e-6. Zero for x <= 0, 1 for y = 0.
TEST(LightingBatch, PowLanesAgainstStdPow) {
  std::vector<float> xs;
  for (int i = 0; i <= 3000; ++i) xs.push_back(float(std::pow(10.0, -30.0 * i / 3000.0)));
  for (int k = 1; k <= 200; ++k) xs.push_back(std::nextafter(1.0f, 0.0f) - float(k) * 1e-7f);
  xs.push_back(std::sqrt(0.5f)), xs.push_back(std::nextafter(std::sqrt(0.5f), 1.0f));  // the mantissa's split
  while (xs.size() % kBatch) xs.push_back(0.5f);
  const float ys[] = {0.0f, 0.37f, 1.0f, 2.5f, 10.0f, 32.0f, 50.0f, 77.7f, 128.0f};
  for (SimdPath path : kSimdPaths) {
    if (!simdSupported(path)) continue;
    double worst = 0.0;
    for (float y : ys)
      for (std::size_t i = 0; i < xs.size(); i += kBatch) {
        float got[kBatch];
        detail::powBatch(path, &xs[i], y, got);
        for (int j = 0; j < kBatch; ++j) {
          const double x = xs[i + std::size_t(j)];
          const double want = y == 0.0f ? 1.0 : std::pow(x, double(y));
          const double t = std::abs(double(y) * std::log2(x));
          if (t > 125.5) {  // 2^t clamped at 2^-126 (lighting_model.cpp's powUnit does the same)
            ASSERT_LE(got[j], 1.7e-38f) << simdName(path) << " x " << x << " y " << y;
            continue;
          }
          const double err = std::abs(double(got[j]) - want) / want;
          worst = std::max(worst, err / (3e-7 + 1.2e-7 * t));
          ASSERT_LE(err, 3e-7 + 1.2e-7 * t) << simdName(path) << " x " << x << " y " << y << ": " << got[j] << " vs " << want;
        }
      }
    const float zeros[kBatch] = {0.0f, -0.0f, -1.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f};
    float got[kBatch];
    detail::powBatch(path, zeros, 5.0f, got);
    for (int j = 0; j < kBatch; ++j) EXPECT_EQ(got[j], 0.0f) << simdName(path);
    detail::powBatch(path, zeros, 0.0f, got);
    for (int j = 0; j < kBatch; ++j) EXPECT_EQ(got[j], 1.0f) << simdName(path);
    std::printf("[ pow      ] %s: worst error %.2f of the bound\n", simdName(path), worst);
  }
}

// The fused paths (AVX2 with FMA, AVX-512) against shade(), lane by lane, within fmaBound
// (simd_guard.h): every branch of EveryLaneIsShadeOfItsPoint, GGX, shadow visibility, colour
// material and the two colours apart; each path the CPU has.
void fusedLanesWithinBound(SimdPath path);

TEST(LightingBatch, FusedLanesAreShadeWithinTheirBound) {
  for (SimdPath path : {SimdPath::Avx2Fma, SimdPath::Avx512}) {
    if (!simdSupported(path)) continue;
    SCOPED_TRACE(simdName(path));
    fusedLanesWithinBound(path);
  }
}

void fusedLanesWithinBound(SimdPath path) {
  const ScopedSimd fused(path);
  std::mt19937 rng(23);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), pos(0.0f, 1.0f);
  int compared = 0;
  double worstOfBound = 0.0;
  for (int config = 0; config < 48; ++config) {
    const Reflection r = config % 3 == 0 ? Reflection::BlinnPhong : config % 3 == 1 ? Reflection::Phong : Reflection::Ggx;
    const LightingState state = randomState(rng, config & 4, r, config & 8);
    Material m;
    m.ambient = {pos(rng), pos(rng), pos(rng), 1.0f};
    m.diffuse = {pos(rng), pos(rng), pos(rng), pos(rng)};
    m.specular = {pos(rng), pos(rng), pos(rng), 1.0f};
    m.emission = {0.1f * pos(rng), 0.0f, 0.1f * pos(rng), 1.0f};
    m.shininess = (config & 16) ? 0.0f : 128.0f * pos(rng);
    m.reflection = r;
    float spotExponent = 0.0f;
    for (const EyeLight& l : state.lights) spotExponent = std::max(spotExponent, l.spot ? l.spotExponent : 0.0f);
    const float bound = fmaBound(m.shininess, spotExponent);
    const PreparedMaterial pm = prepareMaterial(state, m);
    const ColorMaterialTerms terms = prepareColorMaterial(state, m, ColorMaterialMode::AmbientAndDiffuse);
    for (int batch = 0; batch < 60; ++batch) {
      const RandomLanes lanes = randomLanes(rng, state.lights.size());
      const SurfaceBatch& in = lanes.in;
      const ColorBatch& colors = lanes.colors;
      const glm::vec3* p = lanes.p;
      const glm::vec3* n = lanes.n;
      for (bool split : {false, true})
        for (bool colour : {false, true}) {
          ColorBatch out, sec;
          const ColorBatch* v = (config & 32) ? lanes.vis.data() : nullptr;
          if (colour)
            shadeBatch(state, terms, in, colors, out, split ? &sec : nullptr, {}, v);
          else
            shadeBatch(state, pm, in, out, split ? &sec : nullptr, {}, v);
          PreparedMaterial lit;
          for (int j = 0; j < kBatch; ++j) {
            if (colour) applyColor(terms, glm::vec4(colors.r[j], colors.g[j], colors.b[j], colors.a[j]), lit);
            const LitColor c = shade(state, colour ? lit : pm, p[j], n[j],
                                     v ? std::span<const glm::vec3>(lanes.laneVis[j]) : std::span<const glm::vec3>());
            const glm::vec4 want = split ? c.primary : combine(c);
            for (int k = 0; k < 4; ++k) {
              const float d = std::abs((&out.r[0])[k * kBatch + j] - want[k]);
              worstOfBound = std::max(worstOfBound, double(d / bound));
              ASSERT_LE(d, bound) << "config " << config << " batch " << batch << " lane " << j << " channel " << k;
            }
            if (split) {
              for (int k = 0; k < 3; ++k)
                ASSERT_NEAR((&sec.r[0])[k * kBatch + j], c.secondary[k], bound) << "secondary, config " << config << " lane " << j;
            }
            ++compared;
          }
        }
    }
  }
  std::printf("[ fused    ] %s: %d points, worst difference %.2f of the bound\n", simdName(path), compared, worstOfBound);
  EXPECT_EQ(compared, 48 * 60 * 4 * kBatch);
}

// A model for the tests of the encoded and paired lanes: config % 4 picks Blinn-Phong, Phong, GGX
// or toon, config & 4 the local viewer, config & 8 separate specular; random lights and a random
// material, its shininess 0 (flat) or up to `shininess`.
struct Model {
  LightingState state;
  PreparedMaterial material;
};
Model modelOf(std::mt19937& rng, int config, bool flat, float shininess) {
  std::uniform_real_distribution<float> pos(0.0f, 1.0f);
  const Reflection r = config % 4 == 0 ? Reflection::BlinnPhong : config % 4 == 1 ? Reflection::Phong
                     : config % 4 == 2 ? Reflection::Ggx : Reflection::Toon;
  Model model{randomState(rng, config & 4, r == Reflection::Toon ? Reflection::BlinnPhong : r, config & 8), {}};
  Material m;
  m.ambient = {pos(rng), pos(rng), pos(rng), 1.0f};
  m.diffuse = {pos(rng), pos(rng), pos(rng), pos(rng)};
  m.specular = {pos(rng), pos(rng), pos(rng), 1.0f};
  m.shininess = flat ? 0.0f : shininess * pos(rng);
  m.reflection = r;
  model.material = prepareMaterial(model.state, m);
  return model;
}

// shadeBatchLinear8 (the lanes lit and encoded in one function, as the raster backend's Phong
// fragments are) against shadeBatch's colours through the image's Encoder, byte for byte, on every
// path this CPU has: Blinn-Phong, Phong, GGX and Toon, exposures 1, 0.37 and 3 (which pushes
// channels past 1, so the clamp is reached), shadows per lane, all lights and a subset.
TEST(LightingBatch, EncodedLanesAreShadeBatchThroughTheEncoder) {
  std::mt19937 rng(41);
  const std::uint32_t subset[] = {1, 2, 4};
  int compared = 0;
  for (SimdPath path : kSimdPaths) {
    if (!simdSupported(path)) continue;
    const ScopedSimd pinned(path);
    for (int config = 0; config < 16; ++config) {
      const Model model = modelOf(rng, config, false, 100.0f);
      const LightingState& state = model.state;
      const PreparedMaterial& pm = model.material;
      for (float exposure : {1.0f, 0.37f, 3.0f})
        for (int batch = 0; batch < 10; ++batch) {
          const RandomLanes lanes = randomLanes(rng, state.lights.size());
          const ColorBatch* vis = (batch & 1) ? lanes.vis.data() : nullptr;
          const LightSet set = (batch & 2) ? LightSet::only(subset) : LightSet{};
          ColorBatch c;
          shadeBatch(state, pm, lanes.in, c, nullptr, set, vis);
          std::uint32_t words[kBatch];
          shadeBatchLinear8(state, pm, lanes.in, exposure, words, set, vis);
          const Encoder encoder{exposure, Encoding::Linear};
          for (int j = 0; j < kBatch; ++j) {
            const std::uint8_t want[4] = {encoder.channel(c.r[j]), encoder.channel(c.g[j]), encoder.channel(c.b[j]), Encoder::alpha(c.a[j])};
            std::uint8_t got[4];
            std::memcpy(got, &words[j], 4);
            for (int k = 0; k < 4; ++k)
              ASSERT_EQ(got[k], want[k]) << simdName(path) << " config " << config << " exposure " << exposure << " lane " << j << " channel " << k;
            ++compared;
          }
        }
    }
  }
  EXPECT_GE(compared, 16 * 3 * 10 * kBatch);  // the SSE2 path at least
}

// shadeBatchLinear8x2 (two batches lit at once, interleaved on AVX-512) against shadeBatchLinear8
// on each half, byte for byte, on every path this CPU has: the four reflection models, both
// viewers, separate specular, all lights and a subset, exposures 1 and 3.
TEST(LightingBatch, PairedBatchesAreEachBatchAlone) {
  std::mt19937 rng(43);
  const std::uint32_t subset[] = {0, 3, 5};
  int compared = 0;
  for (SimdPath path : kSimdPaths) {
    if (!simdSupported(path)) continue;
    const ScopedSimd pinned(path);
    for (int config = 0; config < 32; ++config) {
      const Model model = modelOf(rng, config, config & 16, 120.0f);
      const LightingState& state = model.state;
      const PreparedMaterial& pm = model.material;
      for (int batch = 0; batch < 8; ++batch) {
        const RandomLanes lo = randomLanes(rng, state.lights.size()), hi = randomLanes(rng, state.lights.size());
        SurfaceBatch2 in;
        for (int j = 0; j < kBatch; ++j)
          for (int h = 0; h < 2; ++h) {
            const SurfaceBatch& b = h ? hi.in : lo.in;
            const int k = j + h * kBatch;
            in.px[k] = b.px[j], in.py[k] = b.py[j], in.pz[k] = b.pz[j], in.nx[k] = b.nx[j], in.ny[k] = b.ny[j], in.nz[k] = b.nz[j];
          }
        const LightSet set = (batch & 1) ? LightSet::only(subset) : LightSet{};
        const float exposure = (batch & 2) ? 3.0f : 1.0f;
        std::uint32_t pair[2 * kBatch], alone[2 * kBatch];
        shadeBatchLinear8x2(state, pm, in, exposure, pair, set);
        shadeBatchLinear8(state, pm, lo.in, exposure, alone, set);
        shadeBatchLinear8(state, pm, hi.in, exposure, alone + kBatch, set);
        for (int j = 0; j < 2 * kBatch; ++j, ++compared)
          ASSERT_EQ(pair[j], alone[j]) << simdName(path) << " config " << config << " batch " << batch << " lane " << j;
      }
    }
  }
  EXPECT_GE(compared, 32 * 8 * 2 * kBatch);
}

// Phong fragments before their perspective division, as the raster's queue keeps them: 1/w in
// [0.05, 20], the position over w, the normal over w (lane % 7 == 3: a zero normal, lane % 7 == 5:
// one of length about 1e-15, whose squares are still normal floats), rows of 2 kBatch lanes.
struct PerspectiveRows {
  alignas(64) float invW[2 * kBatch], p[3][2 * kBatch], n[3][2 * kBatch];
  PerspectiveLanes lanes(bool negate, bool renormalize) const {
    PerspectiveLanes in;
    in.invW = invW;
    for (int k = 0; k < 3; ++k) in.p[k] = p[k], in.n[k] = n[k];
    in.negate = negate, in.renormalize = renormalize;
    return in;
  }
};
PerspectiveRows randomRows(std::mt19937& rng) {
  std::uniform_real_distribution<float> logW(std::log(0.05f), std::log(20.0f)), unit(-1.0f, 1.0f);
  PerspectiveRows r;
  for (int j = 0; j < 2 * kBatch; ++j) {
    r.invW[j] = std::exp(logW(rng));
    const float scale = j % 7 == 3 ? 0.0f : j % 7 == 5 ? 1e-15f : 1.0f;
    for (int k = 0; k < 3; ++k) {
      r.p[k][j] = (k == 2 ? -3.0f + unit(rng) : unit(rng)) * r.invW[j];
      r.n[k][j] = unit(rng) * scale * r.invW[j];
    }
  }
  return r;
}
bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// perspectiveDivide against the division written out lane by lane (PerspectiveLanes' rule:
// w = 1 / (1/w), position * w, normal * w, divided by glm::length's value when renormalized, a
// zero normal left zero, negated for a back face), bit for bit, on 16 and 32 lanes from lanes 0
// and kBatch.
TEST(LightingBatch, PerspectiveDivideIsTheDivisionLaneByLane) {
  std::mt19937 rng(47);
  int compared = 0;
  for (int round = 0; round < 20; ++round) {
    const PerspectiveRows rows = randomRows(rng);
    for (int mode = 0; mode < 4; ++mode) {
      const bool negate = mode & 1, renormalize = mode & 2;
      const PerspectiveLanes in = rows.lanes(negate, renormalize);
      SurfaceBatch one, two;
      SurfaceBatch2 pair;
      perspectiveDivide(in, 0, one);
      perspectiveDivide(in, kBatch, two);
      perspectiveDivide(in, 0, pair);
      for (int j = 0; j < 2 * kBatch; ++j, ++compared) {
        const float w = 1.0f / rows.invW[j];
        const float want[3] = {rows.p[0][j] * w, rows.p[1][j] * w, rows.p[2][j] * w};
        float m[3] = {rows.n[0][j] * w, rows.n[1][j] * w, rows.n[2][j] * w};
        const float len = std::sqrt((m[0] * m[0] + m[1] * m[1]) + m[2] * m[2]);
        const float sign = negate ? -1.0f : 1.0f;
        for (float& c : m) c = !renormalize ? c * sign : len > 0.0f ? (c / len) * sign : 0.0f;
        const SurfaceBatch& half = j < kBatch ? one : two;
        const int h = j % kBatch;
        const float gotHalf[6] = {half.px[h], half.py[h], half.pz[h], half.nx[h], half.ny[h], half.nz[h]};
        const float gotPair[6] = {pair.px[j], pair.py[j], pair.pz[j], pair.nx[j], pair.ny[j], pair.nz[j]};
        for (int k = 0; k < 6; ++k) {
          const float expected = k < 3 ? want[k] : m[k - 3];
          ASSERT_TRUE(sameBits(gotHalf[k], expected)) << "mode " << mode << " lane " << j << " component " << k << ": "
                                                      << gotHalf[k] << " != " << expected;
          ASSERT_TRUE(sameBits(gotPair[k], expected)) << "pair, mode " << mode << " lane " << j << " component " << k;
        }
        if (renormalize && j % 7 == 3) {
          EXPECT_EQ(m[0], 0.0f);  // zero stays zero
        }
        if (renormalize && j % 7 == 5) {
          EXPECT_NEAR(m[0] * m[0] + m[1] * m[1] + m[2] * m[2], 1.0f, 1e-5f);  // tiny: unit
        }
      }
    }
  }
  EXPECT_EQ(compared, 20 * 4 * 2 * kBatch);
}

// shadeBatchLinear8x2 on lanes before their division (AVX-512 divides in the lighting's registers)
// against the same on perspectiveDivide's points, byte for byte, on every path this CPU has: the
// four reflection models, both viewers, negated and renormalized normals, zero normals.
TEST(LightingBatch, PerspectivePairsAreTheirDividedPoints) {
  std::mt19937 rng(53);
  int compared = 0;
  for (SimdPath path : kSimdPaths) {
    if (!simdSupported(path)) continue;
    const ScopedSimd pinned(path);
    for (int config = 0; config < 16; ++config) {
      const Model model = modelOf(rng, config, false, 120.0f);
      for (int mode = 0; mode < 4; ++mode) {
        const PerspectiveRows rows = randomRows(rng);
        const PerspectiveLanes in = rows.lanes(mode & 1, mode & 2);
        SurfaceBatch2 points;
        perspectiveDivide(in, 0, points);
        std::uint32_t direct[2 * kBatch], divided[2 * kBatch];
        shadeBatchLinear8x2(model.state, model.material, in, 1.0f, direct);
        shadeBatchLinear8x2(model.state, model.material, points, 1.0f, divided);
        for (int j = 0; j < 2 * kBatch; ++j, ++compared)
          ASSERT_EQ(direct[j], divided[j]) << simdName(path) << " config " << config << " mode " << mode << " lane " << j;
      }
    }
  }
  EXPECT_GE(compared, 16 * 4 * 2 * kBatch);
}

}  // namespace
}  // namespace glint
