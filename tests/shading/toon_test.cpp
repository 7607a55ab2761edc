// Toon shading (Reflection::Toon, docs/scene-format.md#toon) against values computed by hand: n.L
// quantised into bands, Angel's two colours, the hard specular step; the scene format's checks.
#include <glint/error.h>
#include <glint/io.h>
#include <glint/lighting.h>

#include "shading/lighting_batch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace {

using namespace glint;

// One white directional light along `toLight` (eye frame, unit), ambient 0.1; no global ambient.
// Material: ambient 0.2, diffuse (0.6, 0.4, 0.2), specular 0.5, shininess `shininess`.
// a_m a_l = 0.02; d_m d_l = (0.6, 0.4, 0.2); s_m s_l = 0.5.
struct Lit {
  LightingState state;
  PreparedMaterial material;
};
Lit setup(const glm::vec3& toLight, const ToonMaterial& toon, float shininess = 4.0f) {
  Scene scene;
  scene.lightModel.ambient = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  Light l;
  l.position = glm::vec4(toLight, 0.0f);
  l.ambient = glm::vec4(0.1f, 0.1f, 0.1f, 1.0f);
  scene.lights.push_back(l);
  Material m;
  m.reflection = Reflection::Toon;
  m.toon = toon;
  m.ambient = glm::vec4(0.2f, 0.2f, 0.2f, 1.0f);
  m.diffuse = glm::vec4(0.6f, 0.4f, 0.2f, 1.0f);
  m.specular = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
  m.shininess = shininess;
  Lit s;
  s.state = makeLightingState(scene, glm::mat4(1.0f));
  s.material = prepareMaterial(s.state, m);
  return s;
}

const glm::vec3 kN(0.0f, 0.0f, 1.0f);

void expectRgb(const glm::vec4& c, const glm::vec3& want) {
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(c[k], want[k], 1e-6f) << "channel " << k;
}

// n.L = 0.6 (L = (0.8, 0, 0.6)): two of the thresholds 0.2, 0.5, 0.8 are at or below it, q = 2/3.
// h = normalize(L + (0, 0, 1)) = (0.8, 0, 1.6) / sqrt(3.2): n.h = 0.894427, ^4 = 0.64 >= 0.5: the
// highlight is on (s_m s_l = 0.5); ^8 = 0.4096 < 0.5: off.
TEST(Toon, BandsQuantiseNDotLAndTheSpecularIsAStep) {
  const ToonMaterial bands;  // [0.2, 0.5, 0.8], specular threshold 0.5
  const Lit on = setup({0.8f, 0.0f, 0.6f}, bands, 4.0f);
  const float q = 2.0f / 3.0f;
  expectRgb(shade(on.state, on.material, glm::vec3(0.0f), kN).primary,
            glm::vec3(0.02f) + q * glm::vec3(0.6f, 0.4f, 0.2f) + glm::vec3(0.5f));
  const Lit off = setup({0.8f, 0.0f, 0.6f}, bands, 8.0f);
  expectRgb(shade(off.state, off.material, glm::vec3(0.0f), kN).primary, glm::vec3(0.02f) + q * glm::vec3(0.6f, 0.4f, 0.2f));
  // n.L = 0.1: below every threshold, no diffuse; n.L = 0.9: all, the full diffuse.
  const Lit dark = setup({std::sqrt(1.0f - 0.01f), 0.0f, 0.1f}, bands, 128.0f);
  expectRgb(shade(dark.state, dark.material, glm::vec3(0.0f), kN).primary, glm::vec3(0.02f));
  const Lit bright = setup({std::sqrt(1.0f - 0.81f), 0.0f, 0.9f}, bands, 128.0f);
  expectRgb(shade(bright.state, bright.material, glm::vec3(0.0f), kN).primary, glm::vec3(0.02f) + glm::vec3(0.6f, 0.4f, 0.2f));
  // Behind: the ambient alone.
  const Lit behind = setup({0.0f, 0.0f, -1.0f}, bands);
  expectRgb(shade(behind.state, behind.material, glm::vec3(0.0f), kN).primary, glm::vec3(0.02f));
}

TEST(Toon, TwoBandsGiveHalves) {
  ToonMaterial t;
  t.bands = {0.5f, 0.95f};
  const Lit s = setup({0.8f, 0.0f, 0.6f}, t, 128.0f);  // n.L 0.6: one of two, q = 1/2
  expectRgb(shade(s.state, s.material, glm::vec3(0.0f), kN).primary, glm::vec3(0.02f) + 0.5f * glm::vec3(0.6f, 0.4f, 0.2f));
}

// Angel's two colours: colors[1] where n.L >= threshold, colors[0] elsewhere, behind too; the
// material's diffuse and the light's colour are not used.
TEST(Toon, TwoColoursSwitchOnNDotL) {
  ToonMaterial t;
  t.twoColor = true;
  t.colors[0] = {0.8f, 0.1f, 0.1f};
  t.colors[1] = {0.95f, 0.9f, 0.1f};
  t.threshold = 0.5f;
  const Lit lit = setup({0.8f, 0.0f, 0.6f}, t, 128.0f);
  expectRgb(shade(lit.state, lit.material, glm::vec3(0.0f), kN).primary, glm::vec3(0.02f) + t.colors[1]);
  const Lit low = setup({std::sqrt(1.0f - 0.09f), 0.0f, 0.3f}, t, 128.0f);
  expectRgb(shade(low.state, low.material, glm::vec3(0.0f), kN).primary, glm::vec3(0.02f) + t.colors[0]);
  const Lit behind = setup({0.0f, 0.0f, -1.0f}, t, 128.0f);
  expectRgb(shade(behind.state, behind.material, glm::vec3(0.0f), kN).primary, glm::vec3(0.02f) + t.colors[0]);
}

// The per-fragment batch is the scalar shade() lane by lane for toon materials.
TEST(Toon, BatchIsTheScalarShade) {
  const Lit s = setup({0.8f, 0.0f, 0.6f}, ToonMaterial{}, 4.0f);
  SurfaceBatch in{};
  for (int j = 0; j < kBatch; ++j) {
    const float a = 0.2f * float(j);
    in.px[j] = float(j);
    in.py[j] = 0.0f;
    in.pz[j] = -3.0f;
    in.nx[j] = std::sin(a);
    in.ny[j] = 0.0f;
    in.nz[j] = std::cos(a);
  }
  ColorBatch out;
  shadeBatch(s.state, s.material, in, out);
  for (int j = 0; j < kBatch; ++j) {
    const glm::vec4 want = combine(shade(s.state, s.material, glm::vec3(in.px[j], in.py[j], in.pz[j]), glm::vec3(in.nx[j], in.ny[j], in.nz[j])));
    EXPECT_EQ(glm::vec4(out.r[j], out.g[j], out.b[j], out.a[j]), want) << "lane " << j;
  }
}

std::string errorOf(const std::string& toon) {
  const std::string json = R"({"materials": {"m": {"reflection": "toon", "toon": )" + toon + R"(}},
    "objects": [{"material": "m", "shape": {"type": "sphere"}}]})";
  try {
    parseScene(json, "toon.json", ".");
  } catch (const Error& e) {
    return e.text();
  }
  return "";
}

TEST(Toon, SceneFormatChecksItsFields) {
  EXPECT_EQ(errorOf(R"({"bands": [0.1, 0.4], "specular_threshold": 0.7})"), "");
  EXPECT_EQ(errorOf(R"({"colors": [[1, 0, 0], [1, 1, 0]], "threshold": 0.3})"), "");
  EXPECT_NE(errorOf(R"({"bands": [0.5, 0.4]})").find("/materials/m/toon/bands/1: the band thresholds ascend"), std::string::npos)
      << errorOf(R"({"bands": [0.5, 0.4]})");
  EXPECT_NE(errorOf(R"({"bands": [0.1, 0.2, 0.3, 0.4, 0.5]})").find("/materials/m/toon/bands"), std::string::npos);
  EXPECT_NE(errorOf(R"({"bands": [0]})").find("(0, 1]"), std::string::npos);
  EXPECT_NE(errorOf(R"({"threshold": 0.5})").find("/materials/m/toon/threshold"), std::string::npos);
  EXPECT_NE(errorOf(R"({"colors": [[1, 0, 0]]})").find("two colours"), std::string::npos);
  EXPECT_NE(errorOf(R"({"colors": [[1, 0, 0], [1, 1, 0]], "bands": [0.5]})").find("not both"), std::string::npos);
  EXPECT_NE(errorOf(R"({"shades": 3})").find("unknown key \"shades\""), std::string::npos);
}

}  // namespace
