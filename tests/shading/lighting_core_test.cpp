// The lighting core (shadeUnclamped): any view vector and a visibility factor per light, against
// values computed by hand from eq. 2.1 (OpenGL 2.1 §2.14.1).
#include <glint/lighting.h>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

using namespace glint;

// One white light at `position` (eye frame), ambient 0.1; material ambient 0.2, diffuse 0.5,
// specular 1, shininess 10; no global ambient. a_m a_l = 0.02, d_m d_l = 0.5, s_m s_l = 1.
struct Lit {
  LightingState state;
  PreparedMaterial material;
};
Lit setup(glm::vec4 position, glm::vec3 attenuation = {1, 0, 0}, bool separate = false, Reflection r = Reflection::BlinnPhong,
            int lights = 1) {
  Scene scene;
  scene.lightModel.ambient = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  scene.lightModel.colorControl = separate ? ColorControl::SeparateSpecular : ColorControl::Single;
  scene.render.reflection = r;
  for (int i = 0; i < lights; ++i) {
    Light l;
    l.position = position;
    l.ambient = glm::vec4(0.1f, 0.1f, 0.1f, 1.0f);
    l.attenuation = attenuation;
    scene.lights.push_back(l);
  }
  Material m;
  m.ambient = glm::vec4(0.2f, 0.2f, 0.2f, 1.0f);
  m.diffuse = glm::vec4(0.5f, 0.5f, 0.5f, 0.75f);
  m.specular = glm::vec4(1.0f);
  m.shininess = 10.0f;
  Lit s;
  s.state = makeLightingState(scene, glm::mat4(1.0f));
  s.material = prepareMaterial(s.state, m);
  return s;
}

const glm::vec3 kOrigin(0.0f), kUp(0.0f, 0.0f, 1.0f);

void expectGrey(const glm::vec3& c, float want, float eps = 1e-6f) {
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(c[k], want, eps) << "channel " << k;
}

TEST(LightingCore, VisibleLightIsTheWholeUnclampedSum) {
  Lit s = setup({0, 0, 1, 0});
  // ambient 0.02 + n.L 1 * 0.5 + (n.h = 1)^10 * 1 = 1.52: not clamped here...
  LightSum sum = shadeUnclamped(s.state, s.material, kOrigin, kUp, kUp);
  expectGrey(sum.primary, 1.52f);
  expectGrey(sum.secondary, 0.0f);
  EXPECT_EQ(sum.alpha, 0.75f);
  // ...and clamped by shade(), which is the core with GL's V and every light visible.
  LitColor c = shade(s.state, s.material, kOrigin, kUp);
  EXPECT_EQ(c.primary, glm::vec4(1.0f, 1.0f, 1.0f, 0.75f));
}

TEST(LightingCore, BlockedLightLeavesOnlyItsAmbientTerm) {
  Lit s = setup({0, 0, 1, 0});
  const glm::vec3 blocked[] = {glm::vec3(0.0f)}, half[] = {glm::vec3(0.5f)};
  expectGrey(shadeUnclamped(s.state, s.material, kOrigin, kUp, kUp, blocked).primary, 0.02f);
  // Half visible (a penumbra): 0.02 + 0.5 * (0.5 + 1) = 0.77.
  expectGrey(shadeUnclamped(s.state, s.material, kOrigin, kUp, kUp, half).primary, 0.77f);
}

TEST(LightingCore, AttenuationActsOnTheAmbientTermOfABlockedLight) {
  // A point light 2 units above, attenuation 1 / (1 + 0.25 d^2) = 0.5.
  Lit s = setup({0, 0, 2, 1}, {1, 0, 0.25f});
  const glm::vec3 blocked[] = {glm::vec3(0.0f)};
  expectGrey(shadeUnclamped(s.state, s.material, kOrigin, kUp, kUp, blocked).primary, 0.01f);
  expectGrey(shadeUnclamped(s.state, s.material, kOrigin, kUp, kUp).primary, 0.76f);  // 0.5 * 1.52
}

TEST(LightingCore, AnyViewVector) {
  // V = (0.6, 0, 0.8), L = n = +z. Blinn: h = (0.6, 0, 1.8) / |..|, (n.h)^2 = 3.24 / 3.6 = 0.9, so
  // (n.h)^10 = 0.9^5 = 0.59049. Phong: r = +z, (r.V)^10 = 0.8^10 = 0.1073741824.
  const glm::vec3 v(0.6f, 0.0f, 0.8f);
  Lit blinn = setup({0, 0, 1, 0});
  expectGrey(shadeUnclamped(blinn.state, blinn.material, kOrigin, kUp, v).primary, 0.02f + 0.5f + 0.59049f, 2e-6f);
  Lit phong = setup({0, 0, 1, 0}, {1, 0, 0}, false, Reflection::Phong);
  expectGrey(shadeUnclamped(phong.state, phong.material, kOrigin, kUp, v).primary, 0.02f + 0.5f + 0.1073741824f, 2e-6f);
  // Seen from below the surface (V . n < 0 does not matter to eq. 2.1): the same h, mirrored.
  const glm::vec3 grazing(1.0f, 0.0f, 0.0f);  // h = (1, 0, 1)/sqrt 2, (n.h)^10 = 0.5^5
  expectGrey(shadeUnclamped(blinn.state, blinn.material, kOrigin, kUp, grazing).primary, 0.52f + 0.03125f, 2e-6f);
}

TEST(LightingCore, SeparateSpecularIsScaledByVisibilityToo) {
  Lit s = setup({0, 0, 1, 0}, {1, 0, 0}, true);
  const glm::vec3 half[] = {glm::vec3(0.5f)};
  LightSum sum = shadeUnclamped(s.state, s.material, kOrigin, kUp, kUp, half);
  expectGrey(sum.primary, 0.02f + 0.25f);
  expectGrey(sum.secondary, 0.5f);
}

TEST(LightingCore, VisibilityIsPerLight) {
  Lit s = setup({0, 0, 1, 0}, {1, 0, 0}, false, Reflection::BlinnPhong, 2);
  const glm::vec3 one[] = {glm::vec3(0.0f), glm::vec3(1.0f)};
  expectGrey(shadeUnclamped(s.state, s.material, kOrigin, kUp, kUp, one).primary, 0.02f + 1.52f);
}

TEST(LightingCore, VisibilityIsPerChannel) {
  // A light seen through red glass (transmissive (1, 0, 0)): only its red diffuse and specular.
  Lit s = setup({0, 0, 1, 0});
  const glm::vec3 red[] = {glm::vec3(1.0f, 0.0f, 0.0f)};
  const glm::vec3 c = shadeUnclamped(s.state, s.material, kOrigin, kUp, kUp, red).primary;
  EXPECT_FLOAT_EQ(c.r, 1.52f);
  EXPECT_FLOAT_EQ(c.g, 0.02f);
  EXPECT_FLOAT_EQ(c.b, 0.02f);
}

TEST(LightingCore, ViewVectorIsGlsV) {
  Lit s = setup({0, 0, 1, 0});
  EXPECT_EQ(viewVector(s.state, glm::vec3(3, 0, -4)), glm::vec3(0, 0, 1));  // infinite viewer
  s.state.model.localViewer = true;
  const glm::vec3 v = viewVector(s.state, glm::vec3(3, 0, -4));  // towards the eye at the origin
  EXPECT_NEAR(v.x, -0.6f, 1e-7f);
  EXPECT_NEAR(v.y, 0.0f, 1e-7f);
  EXPECT_NEAR(v.z, 0.8f, 1e-7f);
}

}  // namespace
