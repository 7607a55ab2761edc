// reflection "ggx" (/work/notes/ggx_spec.md) in the CPU lighting code: shade() against a sum of the
// hand-checked one-light ggx() (src/shading/ggx.cpp), hand-computed pixels, the 8-wide batch
// against shade() lane by lane, colour material, shadows in shadeUnclamped, and a raster render.
#include <glint/lighting.h>
#include <glint/raster.h>
#include <glint/scene.h>
#include <glint/shapes.h>

#include "shading/ggx.h"
#include "shading/lighting_batch.h"
#include "simd_guard.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <random>

namespace glint {
namespace {

glm::vec3 clamp01(const glm::vec3& c) { return glm::clamp(c, glm::vec3(0.0f), glm::vec3(1.0f)); }

Material ggxMaterial(const glm::vec4& baseColor, float metallic, float roughness, const glm::vec3& emissive = {},
                     float ao = 1.0f) {
  Material m;
  m.reflection = Reflection::Ggx;
  PbrMaterial p;
  p.baseColor = baseColor;
  p.metallic = metallic;
  p.roughness = roughness;
  p.emissive = emissive;
  p.ao = ao;
  m.pbr = p;
  // GL terms that GGX must ignore.
  m.ambient = {0.9f, 0.1f, 0.5f, 1.0f};
  m.diffuse = {0.1f, 0.9f, 0.3f, 0.25f};
  m.specular = {1, 1, 1, 1};
  m.emission = {0.3f, 0.0f, 0.0f, 1.0f};
  m.shininess = 10.0f;
  return m;
}

// The spec's sum with ggx() per light: primary (and secondary under separate specular) unclamped.
struct RefSum {
  glm::vec3 primary{0.0f}, secondary{0.0f};
};
RefSum reference(const LightingState& s, const PbrMaterial& pbr, const glm::vec3& p, const glm::vec3& n,
                 const glm::vec3& v) {
  const GgxSurface surface{glm::vec3(pbr.baseColor), pbr.metallic, pbr.roughness};
  RefSum out;
  out.primary = pbr.emissive + glm::vec3(s.model.ambient) * glm::vec3(pbr.baseColor) * pbr.ao;
  for (const EyeLight& l : s.lights) {
    glm::vec3 L = l.position;
    float att = 1.0f;
    if (!l.directional) {
      // As the spec words it: L = d / |d|, att = 1 / |d|^2.
      const glm::vec3 d = l.position - p;
      const float dist = glm::length(d);
      L = d / dist;
      att = 1.0f / (dist * dist);
    }
    float spot = 1.0f;
    if (l.spot) {
      const float t = glm::dot(-L, l.spotDirection);
      if (t < l.cosCutoff) continue;
      spot = l.spotExponent == 0.0f ? 1.0f : std::exp2(l.spotExponent * std::log2(t));  // GL's spot factor
    }
    const GgxTerms t = ggx(surface, n, v, L, glm::vec3(l.diffuse) * l.intensity * att * spot);
    if (s.model.colorControl == ColorControl::SeparateSpecular) {
      const glm::vec3 incoming = glm::vec3(l.diffuse) * l.intensity * att * spot;
      out.primary += t.diffuse * incoming * t.nDotL;
      out.secondary += t.specular * incoming * t.nDotL;
    } else {
      out.primary += t.radiance;
    }
  }
  return out;
}

LightingState randomState(std::mt19937& rng, int lights, bool separate, bool localViewer) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), pos(0.0f, 1.0f);
  LightingState s;
  s.model.localViewer = localViewer;  // GGX ignores it: v = normalize(-p) always
  s.model.colorControl = separate ? ColorControl::SeparateSpecular : ColorControl::Single;
  s.model.ambient = {0.2f * pos(rng), 0.2f * pos(rng), 0.2f * pos(rng), 1.0f};
  for (int i = 0; i < lights; ++i) {
    Light l;
    const int kind = i % 3;  // directional, point, spot
    l.position = {3 * u(rng), 3 * u(rng), 1 + 3 * pos(rng), kind == 0 ? 0.0f : 1.0f};
    l.ambient = {0.5f, 0.5f, 0.5f, 1.0f};  // not used by GGX
    l.diffuse = {pos(rng), pos(rng), pos(rng), 1.0f};
    l.specular = {pos(rng), pos(rng), pos(rng), 1.0f};
    l.intensity = kind == 0 ? 0.5f + pos(rng) : 2.0f + 10.0f * pos(rng);
    l.attenuation = {1.0f, 0.5f, 0.25f};  // not used by GGX
    if (kind == 2) {
      l.spotCutoff = 20.0f + 60.0f * pos(rng);
      l.spotExponent = i == 2 ? 0.0f : 30.0f * pos(rng);
      l.spotDirection = {0.3f * u(rng), 0.3f * u(rng), -1.0f};
    }
    s.lights.push_back(resolveLight(l, glm::mat4(1.0f)));
  }
  return s;
}

Material randomMaterial(std::mt19937& rng) {
  std::uniform_real_distribution<float> pos(0.0f, 1.0f);
  const float metallic = pos(rng) < 0.3f ? 1.0f : pos(rng);
  const float roughness = pos(rng) < 0.1f ? 0.0f : pos(rng);
  return ggxMaterial({pos(rng), pos(rng), pos(rng), pos(rng)}, metallic, roughness,
                     {0.05f * pos(rng), 0.05f * pos(rng), 0.0f}, pos(rng));
}

void randomPoint(std::mt19937& rng, glm::vec3& p, glm::vec3& n) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), pos(0.0f, 1.0f);
  p = {2 * u(rng), 2 * u(rng), -3 - 2 * pos(rng)};
  n = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + glm::vec3(0, 0, 0.5f));
}

TEST(LightingGgx, ShadeIsTheSumOfGgxPerLight) {
  std::mt19937 rng(11);
  float worst = 0.0f;
  int compared = 0;
  for (int config = 0; config < 24; ++config) {
    const LightingState s = randomState(rng, 1 + config % 6, config & 1, config & 2);
    const Material m = randomMaterial(rng);
    const PreparedMaterial pm = prepareMaterial(s, m);
    ASSERT_EQ(pm.reflection, Reflection::Ggx);
    for (int i = 0; i < 200; ++i) {
      glm::vec3 p, n;
      randomPoint(rng, p, n);
      const LitColor got = shade(s, pm, p, n);
      const RefSum want = reference(s, *m.pbr, p, n, glm::normalize(-p));
      const glm::vec3 wp = clamp01(want.primary), ws = clamp01(want.secondary);
      for (int k = 0; k < 3; ++k) {
        worst = std::max({worst, std::abs(got.primary[k] - wp[k]), std::abs(got.secondary[k] - ws[k])});
        ASSERT_NEAR(got.primary[k], wp[k], 2e-5f) << "config " << config << " point " << i << " channel " << k;
        ASSERT_NEAR(got.secondary[k], ws[k], 2e-5f) << "config " << config << " point " << i << " channel " << k;
      }
      ASSERT_EQ(got.primary.a, glm::clamp(m.pbr->baseColor.a, 0.0f, 1.0f));
      ASSERT_EQ(got.secondary.a, 0.0f);
      ++compared;
    }
  }
  std::printf("[ ggx      ] %d points, worst difference from the ggx() sum %.3g\n", compared, double(worst));
}

TEST(LightingGgx, PbrDefaultsWhenTheMaterialHasNone) {
  LightingState s;
  s.lights.push_back(resolveLight(Light{}, glm::mat4(1.0f)));  // directional (0, 0, 1), white
  Material m;
  m.reflection = Reflection::Ggx;
  const PreparedMaterial pm = prepareMaterial(s, m);
  EXPECT_EQ(pm.baseColor, glm::vec3(1.0f));
  EXPECT_EQ(pm.metallic, 0.0f);
  EXPECT_EQ(pm.roughness, 0.5f);
  EXPECT_EQ(pm.alpha, 1.0f);
  // The scene's reflection applies when the material names none.
  s.reflection = Reflection::Ggx;
  EXPECT_EQ(prepareMaterial(s, Material{}).reflection, Reflection::Ggx);
}

// Hand-computed pixels (double precision, from the spec's formulas: /tmp/ggxr/hand.py's steps
// written out below). Eye-space points, unit normals; v = normalize(-p).
TEST(LightingGgx, HandComputedValues) {
  {
    // 1. Head on: p = (0, 0, -5), n = v = L = (0, 0, 1), directional white light, C = (0.8, 0.3, 0.2),
    //    m = 0, r = 0.5, ambient 0. a2 = 0.0625, n.h = 1: D = 1 / (pi 0.0625) = 5.092958, G = 1,
    //    F = 0.04; specular = 5.092958 * 0.04 / (4 + 1e-4) = 0.0509283; diffuse = 0.96 C / pi
    //    = (0.244462, 0.0916732, 0.0611155); sum = (0.2953903, 0.1426016, 0.1120438).
    LightingState s;
    s.model.ambient = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
    s.lights.push_back(resolveLight(Light{}, glm::mat4(1.0f)));
    const LitColor c = shade(s, ggxMaterial({0.8f, 0.3f, 0.2f, 1.0f}, 0.0f, 0.5f), {0, 0, -5}, {0, 0, 1});
    EXPECT_NEAR(c.primary.r, 0.2953903f, 2e-6f);
    EXPECT_NEAR(c.primary.g, 0.1426016f, 2e-6f);
    EXPECT_NEAR(c.primary.b, 0.1120438f, 2e-6f);
    EXPECT_EQ(c.primary.a, 1.0f);
  }
  {
    // 2. A point light at distance 2: p = (0, 0, -4), light at (0, 1.2, -2.4), so d = (0, 1.2, 1.6),
    //    |d| = 2, L = (0, 0.6, 0.8), att = 1/4; diffuse (1, 0.5, 0.25), intensity 2: incoming
    //    (0.5, 0.25, 0.125). GL attenuation (1, 1, 1) must be ignored. n = v = (0, 0, 1),
    //    C = (0.5, 0.7, 0.9, 0.6), m = 0, r = 0.6, emissive (0.01, 0.02, 0.03), ao 0.5, ambient 0.1.
    //    n.l = 0.8, h = normalize(0, 0.6, 1.8) = (0, 0.3162278, 0.9486833), n.h = h.v = 0.9486833;
    //    a2 = 0.1296, k = 0.32: D = 0.8789777, G = G1(1) G1(0.8) = 0.9259259;
    //    F = 0.04 + 0.96 (1 - 0.9486833)^5 = 0.0400003; specular = D G F / (3.2 + 1e-4) = 0.0101731;
    //    diffuse = (1 - F) C / pi = (0.1527887, 0.2139042, 0.2750196).
    //    constant = emissive + 0.1 C 0.5 = (0.035, 0.055, 0.075);
    //    red = 0.035 + (0.1527887 + 0.0101731) * 0.5 * 0.8 = 0.1001847; green 0.0998155; blue 0.1035193.
    LightingState s;
    s.model.ambient = glm::vec4(0.1f, 0.1f, 0.1f, 1.0f);
    Light l;
    l.position = {0.0f, 1.2f, -2.4f, 1.0f};
    l.diffuse = {1.0f, 0.5f, 0.25f, 1.0f};
    l.intensity = 2.0f;
    l.attenuation = {1.0f, 1.0f, 1.0f};
    s.lights.push_back(resolveLight(l, glm::mat4(1.0f)));
    const LitColor c =
        shade(s, ggxMaterial({0.5f, 0.7f, 0.9f, 0.6f}, 0.0f, 0.6f, {0.01f, 0.02f, 0.03f}, 0.5f), {0, 0, -4}, {0, 0, 1});
    EXPECT_NEAR(c.primary.r, 0.1001847f, 2e-6f);
    EXPECT_NEAR(c.primary.g, 0.0998155f, 2e-6f);
    EXPECT_NEAR(c.primary.b, 0.1035193f, 2e-6f);
    EXPECT_EQ(c.primary.a, 0.6f);
    EXPECT_EQ(c.secondary, glm::vec4(0.0f));
  }
  {
    // 3. A metal under separate specular: C = (0.9, 0.6, 0.2), m = 1, r = 0.3, p = (0, 0, -3),
    //    n = v = (0, 0, 1), directional light L = (0.6, 0, 0.8), white, intensity 3, ambient 0.2.
    //    F0 = C, diffuse 0: primary = 0.2 C = (0.18, 0.12, 0.04).
    //    h = (0.3162278, 0, 0.9486833), n.h = h.v = 0.9486833; a2 = 0.0081, k = 0.21125:
    //    D = 0.2239838, G = 0.9498367, F = (0.9, 0.6000001, 0.2000003);
    //    specular = D G F / (3.2 + 1e-4) = (0.0598335, 0.039889, 0.0132964);
    //    secondary = specular * 3 * 0.8 = (0.1436005, 0.0957337, 0.0319113).
    LightingState s;
    s.model.ambient = glm::vec4(0.2f, 0.2f, 0.2f, 1.0f);
    s.model.colorControl = ColorControl::SeparateSpecular;
    Light l;
    l.position = {0.6f, 0.0f, 0.8f, 0.0f};
    l.intensity = 3.0f;
    s.lights.push_back(resolveLight(l, glm::mat4(1.0f)));
    const LitColor c = shade(s, ggxMaterial({0.9f, 0.6f, 0.2f, 1.0f}, 1.0f, 0.3f), {0, 0, -3}, {0, 0, 1});
    EXPECT_NEAR(c.primary.r, 0.18f, 2e-6f);
    EXPECT_NEAR(c.primary.g, 0.12f, 2e-6f);
    EXPECT_NEAR(c.primary.b, 0.04f, 2e-6f);
    EXPECT_NEAR(c.secondary.r, 0.1436005f, 2e-6f);
    EXPECT_NEAR(c.secondary.g, 0.0957337f, 2e-6f);
    EXPECT_NEAR(c.secondary.b, 0.0319113f, 2e-6f);
    const glm::vec4 sum = combine(c);
    EXPECT_NEAR(sum.r, 0.18f + 0.1436005f, 4e-6f);
  }
}

TEST(LightingGgx, ShadowsScaleTheRadiance) {
  std::mt19937 rng(5);
  const LightingState s = randomState(rng, 3, false, false);
  const PreparedMaterial pm = prepareMaterial(s, randomMaterial(rng));
  const glm::vec3 p{0.1f, 0.2f, -4.0f}, n = glm::normalize(glm::vec3(0.1f, 0.1f, 1.0f)), v = glm::normalize(-p);
  const LightSum all = shadeUnclamped(s, pm, p, n, v);
  const glm::vec3 none[3] = {glm::vec3(0.0f), glm::vec3(0.0f), glm::vec3(0.0f)};
  const LightSum dark = shadeUnclamped(s, pm, p, n, v, none);
  EXPECT_EQ(dark.primary, pm.sceneColor);  // no per-light ambient under GGX
  EXPECT_EQ(dark.secondary, glm::vec3(0.0f));
  // Each light's part scales with its visibility.
  glm::vec3 parts(0.0f);
  for (int i = 0; i < 3; ++i) {
    glm::vec3 only[3] = {glm::vec3(0.0f), glm::vec3(0.0f), glm::vec3(0.0f)};
    only[i] = glm::vec3(1.0f);
    parts += shadeUnclamped(s, pm, p, n, v, only).primary - pm.sceneColor;
  }
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(all.primary[k] - pm.sceneColor[k], parts[k], 1e-6f);
  const glm::vec3 half[3] = {glm::vec3(0.5f), glm::vec3(0.5f), glm::vec3(0.5f)};
  const LightSum h = shadeUnclamped(s, pm, p, n, v, half);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(h.primary[k] - pm.sceneColor[k], 0.5f * parts[k], 1e-6f);
}

TEST(LightingGgx, ColorMaterialReplacesTheBaseColor) {
  std::mt19937 rng(3);
  const LightingState s = randomState(rng, 4, true, false);
  const Material m = randomMaterial(rng);
  const glm::vec4 c{0.6f, 0.3f, 0.1f, 0.5f};
  Material replaced = m;
  replaced.pbr->baseColor = c;
  const glm::vec3 p{0.2f, -0.1f, -4.0f}, n = glm::normalize(glm::vec3(0.2f, 0.1f, 1.0f));
  const ColorMaterialMode modes[] = {ColorMaterialMode::Diffuse, ColorMaterialMode::AmbientAndDiffuse,
                                     ColorMaterialMode::Ambient, ColorMaterialMode::Specular,
                                     ColorMaterialMode::Emission};
  for (ColorMaterialMode mode : modes) {
    const bool tracks = mode == ColorMaterialMode::Diffuse || mode == ColorMaterialMode::AmbientAndDiffuse;
    const ColorMaterialTerms t = prepareColorMaterial(s, m, mode);
    PreparedMaterial out;
    applyColor(t, c, out);
    const LitColor got = shade(s, out, p, n);
    const LitColor want = shade(s, tracks ? replaced : m, p, n);
    EXPECT_EQ(got.primary, want.primary) << int(mode);
    EXPECT_EQ(got.secondary, want.secondary) << int(mode);
  }
}

// The batch against shade() + combine() (or the two colours apart), lane by lane.
void expectLanes(const ColorBatch& got, const glm::vec4* want, float tol, const char* what, int config, int batch,
                 float& worst) {
  for (int j = 0; j < kBatch; ++j) {
    const float g[4] = {got.r[j], got.g[j], got.b[j], got.a[j]};
    for (int k = 0; k < 4; ++k) {
      const float d = std::abs(g[k] - want[j][k]);
      worst = std::max(worst, d);
      ASSERT_LE(d, tol) << what << " config " << config << " batch " << batch << " lane " << j << " channel " << k
                        << ": batch " << g[k] << ", shade() " << want[j][k];
    }
  }
}

TEST(LightingGgx, BatchLanesAreShadeOfTheirPoints) {
  const ScopedSimd exact(SimdPath::Sse2);  // the exact path (AVX2 gives its bits)
  std::mt19937 rng(17);
  float worst = 0.0f;
  int compared = 0;
  for (int config = 0; config < 16; ++config) {
    const LightingState s = randomState(rng, 1 + config % 6, config & 1, config & 2);
    const Material m = randomMaterial(rng);
    const PreparedMaterial pm = prepareMaterial(s, m);
    const ColorMaterialMode mode = (config & 4) ? ColorMaterialMode::AmbientAndDiffuse
                                   : (config & 8) ? ColorMaterialMode::Diffuse
                                                  : ColorMaterialMode::Emission;
    const ColorMaterialTerms terms = prepareColorMaterial(s, m, mode);
    std::uniform_real_distribution<float> pos(0.0f, 1.0f);
    for (int batch = 0; batch < 200; ++batch) {
      SurfaceBatch in;
      ColorBatch colors;
      glm::vec3 p[kBatch], n[kBatch];
      for (int j = 0; j < kBatch; ++j) {
        randomPoint(rng, p[j], n[j]);
        if (batch == 0 && j == 0) n[j] = glm::vec3(0.0f);  // a zero normal: the constant term only
        if (batch == 0 && j == 1) p[j] = {0.0f, 0.0f, -2.0f}, n[j] = {0, 0, 1};  // head on
        in.px[j] = p[j].x, in.py[j] = p[j].y, in.pz[j] = p[j].z;
        in.nx[j] = n[j].x, in.ny[j] = n[j].y, in.nz[j] = n[j].z;
        colors.r[j] = pos(rng), colors.g[j] = pos(rng), colors.b[j] = pos(rng), colors.a[j] = pos(rng);
      }
      glm::vec4 want[kBatch], wantPrimary[kBatch], wantSecondary[kBatch], wantColor[kBatch], wantColorPrimary[kBatch],
          wantColorSecondary[kBatch];
      for (int j = 0; j < kBatch; ++j) {
        const LitColor c = shade(s, pm, p[j], n[j]);
        want[j] = combine(c);
        wantPrimary[j] = c.primary;
        wantSecondary[j] = c.secondary;
        PreparedMaterial colored;
        applyColor(terms, {colors.r[j], colors.g[j], colors.b[j], colors.a[j]}, colored);
        const LitColor cc = shade(s, colored, p[j], n[j]);
        wantColor[j] = combine(cc);
        wantColorPrimary[j] = cc.primary;
        wantColorSecondary[j] = cc.secondary;
      }
      ColorBatch out, sse2, prim, sec, colorOut, colorPrim, colorSec;
      shadeBatch(s, pm, in, out);
      detail::shadeBatchOn(SimdPath::Sse2, s, pm, in, sse2);
      ASSERT_EQ(std::memcmp(&sse2, &out, sizeof out), 0) << "config " << config << " batch " << batch;
      if (simdSupported(SimdPath::Avx2)) {
        ColorBatch avx2;
        detail::shadeBatchOn(SimdPath::Avx2, s, pm, in, avx2);
        ASSERT_EQ(std::memcmp(&avx2, &out, sizeof out), 0) << "config " << config << " batch " << batch;
      }
      shadeBatch(s, pm, in, prim, &sec);
      shadeBatch(s, terms, in, colors, colorOut);
      shadeBatch(s, terms, in, colors, colorPrim, &colorSec);
      // Without spot lights the lanes are shade()'s own bits; spot exponents go through the
      // batch's polynomial x^y (relative error below 1e-6), as on the GL path.
      constexpr float kTol = 1e-6f;
      expectLanes(out, want, kTol, "combined", config, batch, worst);
      expectLanes(prim, wantPrimary, kTol, "primary", config, batch, worst);
      expectLanes(sec, wantSecondary, kTol, "secondary", config, batch, worst);
      expectLanes(colorOut, wantColor, kTol, "colour", config, batch, worst);
      expectLanes(colorPrim, wantColorPrimary, kTol, "colour primary", config, batch, worst);
      expectLanes(colorSec, wantColorSecondary, kTol, "colour secondary", config, batch, worst);
      compared += kBatch;
    }
  }
  std::printf("[ ggx batch] %d points, worst difference from shade() %.3g\n", compared, double(worst));
}

TEST(LightingGgx, BatchWithoutSpotsIsBitIdentical) {
  const ScopedSimd exact(SimdPath::Sse2);  // the exact path (AVX2 gives its bits)
  std::mt19937 rng(23);
  for (int config = 0; config < 8; ++config) {
    LightingState s = randomState(rng, 4, config & 1, false);
    std::erase_if(s.lights, [](const EyeLight& l) { return l.spot; });
    const Material m = randomMaterial(rng);
    const PreparedMaterial pm = prepareMaterial(s, m);
    const ColorMaterialTerms terms = prepareColorMaterial(s, m, ColorMaterialMode::Diffuse);
    for (int batch = 0; batch < 100; ++batch) {
      SurfaceBatch in;
      ColorBatch colors;
      glm::vec3 p[kBatch], n[kBatch];
      for (int j = 0; j < kBatch; ++j) {
        randomPoint(rng, p[j], n[j]);
        in.px[j] = p[j].x, in.py[j] = p[j].y, in.pz[j] = p[j].z;
        in.nx[j] = n[j].x, in.ny[j] = n[j].y, in.nz[j] = n[j].z;
        colors.r[j] = 0.1f * float(j), colors.g[j] = 0.5f, colors.b[j] = 0.9f - 0.1f * float(j), colors.a[j] = 0.7f;
      }
      ColorBatch out, colorOut;
      shadeBatch(s, pm, in, out);
      shadeBatch(s, terms, in, colors, colorOut);
      for (int j = 0; j < kBatch; ++j) {
        const glm::vec4 want = combine(shade(s, pm, p[j], n[j]));
        PreparedMaterial colored;
        applyColor(terms, {colors.r[j], colors.g[j], colors.b[j], colors.a[j]}, colored);
        const glm::vec4 wantColor = combine(shade(s, colored, p[j], n[j]));
        const float got[4] = {out.r[j], out.g[j], out.b[j], out.a[j]};
        const float gotColor[4] = {colorOut.r[j], colorOut.g[j], colorOut.b[j], colorOut.a[j]};
        for (int k = 0; k < 4; ++k) {
          ASSERT_EQ(got[k], want[k]) << "config " << config << " batch " << batch << " lane " << j << " channel " << k;
          ASSERT_EQ(gotColor[k], wantColor[k]) << "config " << config << " batch " << batch << " lane " << j;
        }
      }
    }
  }
}

// A GGX sphere lit from the eye, rendered by the raster backend (linear 8-bit output): at the
// centre pixel n = v = l, so the head-on value applies: red 0.2953903 -> round(75.325) = 75,
// green 0.1426016 -> 36.363 -> 36, blue 0.1120438 -> 28.571 -> 29.
Scene ggxSphereScene(Shading shading) {
  Scene s;
  s.image.width = s.image.height = 33;  // odd: the centre pixel's centre is the image's
  s.image.encoding = Encoding::Linear;
  s.image.background = {0, 0, 0, 1};
  s.camera.projection = Projection::Orthographic;
  s.camera.left = s.camera.bottom = -1.2f;
  s.camera.right = s.camera.top = 1.2f;
  s.camera.eye = {0, 0, 3};
  s.camera.center = {0, 0, 0};
  s.lightModel.ambient = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  s.render.shading = shading;
  s.render.reflection = Reflection::Ggx;
  Light l;
  l.frame = LightFrame::Eye;
  l.position = {0.0f, 0.0f, 1.0f, 0.0f};  // from the eye
  s.lights.push_back(l);
  Object o;
  o.mesh = std::make_shared<const Mesh>(makeSphere(1.0f, 5, SphereBase::Icosahedron, SphereNormals::Vertex));
  PbrMaterial pbr;
  pbr.baseColor = {0.8f, 0.3f, 0.2f, 1.0f};
  pbr.metallic = 0.0f;
  pbr.roughness = 0.5f;
  o.material.pbr = pbr;  // reflection from render.reflection
  o.material.diffuse = {0.0f, 0.0f, 1.0f, 1.0f};  // GL terms, ignored
  s.objects.push_back(o);
  return s;
}

TEST(LightingGgx, RasterSphereCentrePixelIsTheHandValue) {
  const struct {
    Shading shading;
    int tolerance;  // bytes
  } cases[] = {{Shading::Phong, 1}, {Shading::Gouraud, 1}, {Shading::Flat, 2}};
  for (const auto& c : cases) {
    const Image img = rasterize(ggxSphereScene(c.shading));
    const std::uint8_t* px = img.pixel(16, 16);
    EXPECT_NEAR(int(px[0]), 75, c.tolerance) << "shading " << int(c.shading);
    EXPECT_NEAR(int(px[1]), 36, c.tolerance) << "shading " << int(c.shading);
    EXPECT_NEAR(int(px[2]), 29, c.tolerance) << "shading " << int(c.shading);
    EXPECT_EQ(int(px[3]), 255);
    // Off the centre the sphere darkens (n.l falls), and the corner is the background.
    EXPECT_LT(int(img.pixel(16, 4)[0]), int(px[0]));
    EXPECT_EQ(int(img.pixel(0, 0)[0]), 0);
  }
}

}  // namespace
}  // namespace glint
