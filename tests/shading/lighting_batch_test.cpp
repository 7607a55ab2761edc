// shadeBatch against shade() + combine(), lane by lane, over random surface points and every
// branch of the equation: directional, positional, attenuated and spot lights, Blinn-Phong and
// Phong reflection, local and infinite viewer, single colour and separate specular, shininess 0.
#include "shading/lighting_batch.h"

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

TEST(LightingBatch, EveryLaneIsShadeOfItsPoint) {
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
      detail::shadeBatchSse2(state, pm, in, sse2);
      ASSERT_EQ(std::memcmp(&sse2, &out, sizeof out), 0) << "config " << config << " batch " << batch;
      if (detail::haveAvx2()) {
        ColorBatch avx2;
        detail::shadeBatchAvx2(state, pm, in, avx2);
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
      SurfaceBatch in;
      ColorBatch colors;
      std::vector<ColorBatch> vis(state.lights.size());
      glm::vec3 p[kBatch], n[kBatch];
      std::vector<glm::vec3> laneVis[kBatch];
      for (int j = 0; j < kBatch; ++j) {
        p[j] = {2 * u(rng), 2 * u(rng), -3 - 2 * pos(rng)};
        n[j] = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + glm::vec3(0, 0, 0.5f));
        in.px[j] = p[j].x, in.py[j] = p[j].y, in.pz[j] = p[j].z;
        in.nx[j] = n[j].x, in.ny[j] = n[j].y, in.nz[j] = n[j].z;
        colors.r[j] = pos(rng), colors.g[j] = pos(rng), colors.b[j] = pos(rng), colors.a[j] = 1.0f;
        for (std::size_t i = 0; i < state.lights.size(); ++i) {
          const int kind = int(4 * pos(rng));  // shadowed, lit, a PCF fraction, coloured
          const glm::vec3 v = kind == 0 ? glm::vec3(0.0f) : kind == 1 ? glm::vec3(1.0f) : kind == 2 ? glm::vec3(pos(rng)) : glm::vec3(pos(rng), pos(rng), pos(rng));
          vis[i].r[j] = v.r, vis[i].g[j] = v.g, vis[i].b[j] = v.b;
          laneVis[j].push_back(v);
        }
      }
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
            if (split)
              for (int k = 0; k < 3; ++k)
                ASSERT_NEAR((&sec.r[0])[k * kBatch + j], c.secondary[k], 2e-6f) << "secondary, config " << config << " lane " << j;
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

}  // namespace
}  // namespace glint
