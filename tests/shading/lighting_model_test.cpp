// Tests of the OpenGL fixed-function lighting equation (OpenGL 2.1 §2.14.1) against values
// derived by hand from /work/shared/reference/opengl-lighting.md:
//
//   c = e_m + a_m*a_global
//     + Σ_i att_i * spot_i * ( a_m*a_li + (n⊙L_i) d_m*d_li + f_i (n⊙h_i)^s s_m*s_li )
//
// Every expected number below is derived in the comment next to it; none was obtained by running
// the code under test.
#include <glint/lighting.h>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

namespace glint {
namespace {

using glm::vec3;
using glm::vec4;

constexpr float kTol = 1e-5f;
const float kInvSqrt2 = 1.0f / std::sqrt(2.0f);  // 0.70710678

void expectRgb(const vec4& c, float r, float g, float b, float tol = kTol) {
  EXPECT_NEAR(c.r, r, tol);
  EXPECT_NEAR(c.g, g, tol);
  EXPECT_NEAR(c.b, b, tol);
}
void expectVec3(const vec3& v, float x, float y, float z, float tol = kTol) {
  EXPECT_NEAR(v.x, x, tol);
  EXPECT_NEAR(v.y, y, tol);
  EXPECT_NEAR(v.z, z, tol);
}
#define EXPECT_RGB(c, ...)                \
  do {                                    \
    SCOPED_TRACE(#c);                     \
    expectRgb((c), __VA_ARGS__);          \
  } while (0)
#define EXPECT_VEC3(v, ...)               \
  do {                                    \
    SCOPED_TRACE(#v);                     \
    expectVec3((v), __VA_ARGS__);         \
  } while (0)

// A scene whose light model contributes nothing (a_global = 0) so each test isolates its term.
Scene darkScene() {
  Scene s;
  s.lightModel.ambient = vec4(0.0f, 0.0f, 0.0f, 1.0f);
  return s;
}

// A light with every colour black; tests switch on the colour they exercise.
Light blackLight(const vec4& position) {
  Light l;
  l.position = position;
  l.ambient = vec4(0.0f, 0.0f, 0.0f, 1.0f);
  l.diffuse = vec4(0.0f, 0.0f, 0.0f, 1.0f);
  l.specular = vec4(0.0f, 0.0f, 0.0f, 1.0f);
  return l;
}

// A material with every colour black (alpha 1).
Material blackMaterial() {
  Material m;
  m.ambient = vec4(0.0f, 0.0f, 0.0f, 1.0f);
  m.diffuse = vec4(0.0f, 0.0f, 0.0f, 1.0f);
  m.specular = vec4(0.0f, 0.0f, 0.0f, 1.0f);
  m.emission = vec4(0.0f, 0.0f, 0.0f, 1.0f);
  m.shininess = 0.0f;
  return m;
}

LightingState stateOf(const Scene& s) { return makeLightingState(s, glm::mat4(1.0f)); }

LightingState oneLight(const Light& l, Scene s = darkScene()) {
  s.lights = {l};
  return stateOf(s);
}

const vec3 kOrigin(0.0f);
const vec3 kUp(0.0f, 0.0f, 1.0f);  // unit normal facing the (infinite) viewer

// ---------------------------------------------------------------------------------------------
// The individual terms.

TEST(LightingEquation, EmissionAlone) {
  // No lights, a_global = 0: c = e_m = (0.1, 0.2, 0.3); the default a_m (0.2) is multiplied by 0.
  Material m;
  m.emission = vec4(0.1f, 0.2f, 0.3f, 1.0f);
  LitColor c = shade(stateOf(darkScene()), m, vec3(1, 2, -3), kUp);
  EXPECT_RGB(c.primary, 0.1f, 0.2f, 0.3f);
  EXPECT_NEAR(c.primary.a, 1.0f, kTol);
}

TEST(LightingEquation, GlobalAmbientTimesMaterialAmbient) {
  // c = e_m + a_m*a_global = (0.1,0,0) + (0.5*0.2, 0.5*0.4, 1.0*0.6) = (0.2, 0.2, 0.6).
  Scene s;
  s.lightModel.ambient = vec4(0.2f, 0.4f, 0.6f, 1.0f);
  Material m = blackMaterial();
  m.emission = vec4(0.1f, 0.0f, 0.0f, 1.0f);
  m.ambient = vec4(0.5f, 0.5f, 1.0f, 1.0f);
  LitColor c = shade(stateOf(s), m, vec3(0, 0, -4), kUp);
  EXPECT_RGB(c.primary, 0.2f, 0.2f, 0.6f);
}

TEST(LightingEquation, DefaultGlobalAmbientWithDefaultMaterial) {
  // Defaults: a_global = 0.2, a_m = 0.2 (Table 2.10 / 6.8): c = 0.2*0.2 = 0.04 in r, g, b.
  Scene s;
  LitColor c = shade(stateOf(s), Material{}, vec3(0, 0, -4), kUp);
  EXPECT_RGB(c.primary, 0.04f, 0.04f, 0.04f);
}

TEST(LightingEquation, LightAmbient) {
  // Only the light's ambient is non-black: c = a_m*a_l = (0.4*0.5, 0.8*0.25, 0.5*1) = (0.2, 0.2, 0.5).
  Light l = blackLight(vec4(0, 0, 1, 0));
  l.ambient = vec4(0.5f, 0.25f, 1.0f, 1.0f);
  Material m = blackMaterial();
  m.ambient = vec4(0.4f, 0.8f, 0.5f, 1.0f);
  LitColor c = shade(oneLight(l), m, kOrigin, kUp);
  EXPECT_RGB(c.primary, 0.2f, 0.2f, 0.5f);
}

TEST(LightingEquation, DiffuseDirectional) {
  // Directional light at (0,1,1,0): L = (0,1,1)/sqrt2, n = (0,0,1), n.L = 1/sqrt2 = 0.70710678.
  // d_m*d_l = (0.8*1, 0.6*0.5, 0.4*1) = (0.8, 0.3, 0.4); times n.L = (0.565685, 0.212132, 0.282843).
  Light l = blackLight(vec4(0, 1, 1, 0));
  l.diffuse = vec4(1.0f, 0.5f, 1.0f, 1.0f);
  Material m = blackMaterial();
  m.diffuse = vec4(0.8f, 0.6f, 0.4f, 1.0f);
  // The position of the point does not matter for a directional light.
  LitColor c = shade(oneLight(l), m, vec3(7, -3, -20), kUp);
  EXPECT_RGB(c.primary, 0.565685f, 0.212132f, 0.282843f);
}

TEST(LightingEquation, DiffusePositional) {
  // Light at (4,0,3,1), P = (1,0,-1): P->light = (3,0,4), |.| = 5, L = (0.6,0,0.8); n.L = 0.8.
  // d_m*d_l = 0.5: c = 0.8*0.5 = 0.4 (default attenuation (1,0,0): att = 1).
  Light l = blackLight(vec4(4, 0, 3, 1));
  l.diffuse = vec4(1.0f);
  Material m = blackMaterial();
  m.diffuse = vec4(0.5f, 0.5f, 0.5f, 1.0f);
  LitColor c = shade(oneLight(l), m, vec3(1, 0, -1), kUp);
  EXPECT_RGB(c.primary, 0.4f, 0.4f, 0.4f);
}

TEST(LightingEquation, SpecularBlinnPhongInfiniteViewer) {
  // Directional L = (1,0,1)/sqrt2 (45 deg from z). Infinite viewer: V = (0,0,1), so
  // h = normalize(L + V) bisects them, 22.5 deg from z: h = (sin 22.5, 0, cos 22.5).
  // n.h = cos 22.5 = 0.92387953; ^4 = ((1 + cos 45)/2)^2 = 0.85355339^2 = 0.72855339.
  // s_m*s_l = (1, 0.5, 0.25): c = (0.728553, 0.364277, 0.182138). Diffuse is black.
  // P is off-axis on purpose: with the infinite viewer V does not depend on P.
  Light l = blackLight(vec4(1, 0, 1, 0));
  l.specular = vec4(1.0f);
  Material m = blackMaterial();
  m.specular = vec4(1.0f, 0.5f, 0.25f, 1.0f);
  m.shininess = 4.0f;
  LitColor c = shade(oneLight(l), m, vec3(3, -2, -7), kUp);
  EXPECT_RGB(c.primary, 0.728553f, 0.364277f, 0.182138f);
}

TEST(LightingEquation, SpecularBlinnPhongInfiniteViewerPositionalLight) {
  // Positional light at P + (1,0,1) with P = (2,1,-3): L = (1,0,1)/sqrt2. Infinite viewer
  // V = (0,0,1) regardless of P: same half vector as above, n.h^4 = 0.72855339.
  Light l = blackLight(vec4(3, 1, -2, 1));
  l.specular = vec4(1.0f);
  Material m = blackMaterial();
  m.specular = vec4(1.0f);
  m.shininess = 4.0f;
  LitColor c = shade(oneLight(l), m, vec3(2, 1, -3), kUp);
  EXPECT_RGB(c.primary, 0.728553f, 0.728553f, 0.728553f);
}

TEST(LightingEquation, SpecularBlinnPhongLocalViewerDirectional) {
  // Local viewer: V = normalize(-P). P = (-sqrt3, 0, -1): V = (sqrt3, 0, 1)/2 = 60 deg from z.
  // Directional L = (0,0,1). h bisects 0 and 60 deg: 30 deg from z; n.h = cos 30 = 0.8660254;
  // ^4 = 0.75^2 = 0.5625. (The infinite viewer would give h = (0,0,1) and 1.)
  Scene s = darkScene();
  s.lightModel.localViewer = true;
  Light l = blackLight(vec4(0, 0, 1, 0));
  l.specular = vec4(1.0f);
  Material m = blackMaterial();
  m.specular = vec4(1.0f);
  m.shininess = 4.0f;
  LitColor c = shade(oneLight(l, s), m, vec3(-std::sqrt(3.0f), 0, -1), kUp);
  EXPECT_RGB(c.primary, 0.5625f, 0.5625f, 0.5625f);

  // Same point with the infinite viewer: h = normalize((0,0,1)+(0,0,1)) = n, n.h = 1: full specular.
  s.lightModel.localViewer = false;
  LitColor ci = shade(oneLight(l, s), m, vec3(-std::sqrt(3.0f), 0, -1), kUp);
  EXPECT_RGB(ci.primary, 1.0f, 1.0f, 1.0f);
}

TEST(LightingEquation, SpecularBlinnPhongLocalViewerPositional) {
  // P = (-2,0,-2): V = normalize(2,0,2) = 45 deg from z. Light at (-2,0,1,1): L = (0,0,1).
  // h at 22.5 deg: n.h^4 = 0.72855339 (see above); s_m = (0.5, 1, 1): c = (0.364277, 0.728553, 0.728553).
  Scene s = darkScene();
  s.lightModel.localViewer = true;
  Light l = blackLight(vec4(-2, 0, 1, 1));
  l.specular = vec4(1.0f);
  Material m = blackMaterial();
  m.specular = vec4(0.5f, 1.0f, 1.0f, 1.0f);
  m.shininess = 4.0f;
  LitColor c = shade(oneLight(l, s), m, vec3(-2, 0, -2), kUp);
  EXPECT_RGB(c.primary, 0.364277f, 0.728553f, 0.728553f);
}

TEST(LightingEquation, PhongReflectionInfiniteViewer) {
  // Phong: r = 2(n.L)n - L. L = (1,0,1)/sqrt2, n = (0,0,1): r = (0,0,sqrt2) - L = (-1,0,1)/sqrt2.
  // V = (0,0,1): r.V = 1/sqrt2; ^4 = 1/4 = 0.25 (Blinn-Phong would give 0.728553).
  Scene s = darkScene();
  s.render.reflection = Reflection::Phong;
  Light l = blackLight(vec4(1, 0, 1, 0));
  l.specular = vec4(1.0f);
  Material m = blackMaterial();
  m.specular = vec4(1.0f);
  m.shininess = 4.0f;
  LightingState st = oneLight(l, s);
  EXPECT_EQ(st.reflection, Reflection::Phong);
  LitColor c = shade(st, m, vec3(0, 0, -5), kUp);
  EXPECT_RGB(c.primary, 0.25f, 0.25f, 0.25f);
}

TEST(LightingEquation, PhongReflectionLocalViewer) {
  // r = (-1,0,1)/sqrt2 (45 deg on the -x side). P = (sqrt3,0,-1): V = (-sqrt3,0,1)/2, 60 deg on the
  // -x side. Angle r..V = 15 deg: r.V = cos 15; ^4 = ((1 + cos 30)/2)^2 = 0.9330127^2 = 0.8705127.
  Scene s = darkScene();
  s.render.reflection = Reflection::Phong;
  s.lightModel.localViewer = true;
  Light l = blackLight(vec4(1, 0, 1, 0));
  l.specular = vec4(1.0f);
  Material m = blackMaterial();
  m.specular = vec4(1.0f);
  m.shininess = 4.0f;
  LitColor c = shade(oneLight(l, s), m, vec3(std::sqrt(3.0f), 0, -1), kUp);
  EXPECT_RGB(c.primary, 0.870513f, 0.870513f, 0.870513f);
}

TEST(LightingEquation, PhongReflectionAwayFromViewerIsZero) {
  // r = (-1,0,1)/sqrt2; P = (-sqrt3,0,-1) gives V 60 deg on the +x side: angle 105 deg, r.V < 0,
  // so (r⊙V)^4 = 0. Only the diffuse remains: n.L = 1/sqrt2, d_m*d_l = 0.5: c = 0.353553.
  Scene s = darkScene();
  s.render.reflection = Reflection::Phong;
  s.lightModel.localViewer = true;
  Light l = blackLight(vec4(1, 0, 1, 0));
  l.specular = vec4(1.0f);
  l.diffuse = vec4(1.0f);
  Material m = blackMaterial();
  m.specular = vec4(1.0f);
  m.diffuse = vec4(0.5f, 0.5f, 0.5f, 1.0f);
  m.shininess = 4.0f;
  LitColor c = shade(oneLight(l, s), m, vec3(-std::sqrt(3.0f), 0, -1), kUp);
  EXPECT_RGB(c.primary, 0.353553f, 0.353553f, 0.353553f);
}

TEST(LightingEquation, ShininessZeroGivesFullSpecular) {
  // s = 0: (n⊙h)^0 = 1 wherever n.L > 0. L = (1,0,1)/sqrt2: c = s_m*s_l = (0.3, 0.6, 0.9).
  Light l = blackLight(vec4(1, 0, 1, 0));
  l.specular = vec4(1.0f);
  Material m = blackMaterial();
  m.specular = vec4(0.3f, 0.6f, 0.9f, 1.0f);
  m.shininess = 0.0f;
  LitColor c = shade(oneLight(l), m, kOrigin, kUp);
  EXPECT_RGB(c.primary, 0.3f, 0.6f, 0.9f);
}

TEST(LightingEquation, ShininessZeroFullSpecularEvenWhenNDotHIsZero) {
  // n = (0.6,0,-0.8), directional L = (1,0,0): n.L = 0.6 > 0, so f = 1. Infinite viewer:
  // h = normalize(1,0,1) = (1,0,1)/sqrt2, n.h = (0.6-0.8)/sqrt2 < 0, n⊙h = 0, and 0^0 = 1:
  // spec = s_m*s_l = 0.5. Diffuse 0.6 * 0.5 = 0.3. c = 0.8.
  Light l = blackLight(vec4(1, 0, 0, 0));
  l.specular = vec4(1.0f);
  l.diffuse = vec4(1.0f);
  Material m = blackMaterial();
  m.specular = vec4(0.5f, 0.5f, 0.5f, 1.0f);
  m.diffuse = vec4(0.5f, 0.5f, 0.5f, 1.0f);
  LitColor c = shade(oneLight(l), m, kOrigin, vec3(0.6f, 0.0f, -0.8f));
  EXPECT_RGB(c.primary, 0.8f, 0.8f, 0.8f);
}

TEST(LightingEquation, FacingAwayKillsDiffuseAndHighlightKeepsAmbient) {
  // n = (0,0,-1), L = (0,0,1): n.L = -1, f = 0. Shininess 0 would give the full specular if f
  // were ignored. What remains: a_global*a_m + a_l*a_m = 0.2*0.2 + 0.5*0.2 = 0.04 + 0.1 = 0.14.
  Scene s;  // default a_global = 0.2
  Light l = blackLight(vec4(0, 0, 1, 0));
  l.ambient = vec4(0.5f, 0.5f, 0.5f, 1.0f);
  l.diffuse = vec4(1.0f);
  l.specular = vec4(1.0f);
  Material m;  // a_m = 0.2, d_m = 0.8
  m.specular = vec4(1.0f);
  m.shininess = 0.0f;
  LitColor c = shade(oneLight(l, s), m, kOrigin, vec3(0, 0, -1));
  EXPECT_RGB(c.primary, 0.14f, 0.14f, 0.14f);
}

TEST(LightingEquation, GrazingLightNDotLZeroHasNoHighlight) {
  // n = (1,0,0), L = (0,0,1): n.L = 0 exactly, f = 0 (f = 1 only for n.L > 0). With s = 0 a
  // wrongly kept highlight would add 1. c = a_m*a_l = 0.2*0.5 = 0.1.
  Light l = blackLight(vec4(0, 0, 1, 0));
  l.ambient = vec4(0.5f, 0.5f, 0.5f, 1.0f);
  l.diffuse = vec4(1.0f);
  l.specular = vec4(1.0f);
  Material m;
  m.specular = vec4(1.0f);
  LitColor c = shade(oneLight(l), m, kOrigin, vec3(1, 0, 0));
  EXPECT_RGB(c.primary, 0.1f, 0.1f, 0.1f);
}

TEST(LightingEquation, SumOfSeveralLights) {
  // Two directional lights: L1 = (0,0,1) (n.L = 1), L2 = (0,1,1)/sqrt2 (n.L = 0.70710678).
  // d_m = 0.5, d_l1 = (0.4,0,0), d_l2 = (0,0.8,0): c = (0.5*0.4*1, 0.5*0.8*0.70710678, 0)
  // = (0.2, 0.282843, 0). Plus a_global*a_m = 0.2*0.2 = 0.04 each: (0.24, 0.322843, 0.04).
  Scene s;
  Light a = blackLight(vec4(0, 0, 1, 0));
  a.diffuse = vec4(0.4f, 0.0f, 0.0f, 1.0f);
  Light b = blackLight(vec4(0, 1, 1, 0));
  b.diffuse = vec4(0.0f, 0.8f, 0.0f, 1.0f);
  s.lights = {a, b};
  Material m;
  m.diffuse = vec4(0.5f, 0.5f, 0.5f, 1.0f);
  LitColor c = shade(stateOf(s), m, kOrigin, kUp);
  EXPECT_RGB(c.primary, 0.24f, 0.322843f, 0.04f);
}

// ---------------------------------------------------------------------------------------------
// Spot lights (eq. 2.3).

// The light used by the spot tests: at (0,0,5,1) above the origin, ambient 0.2, diffuse and
// specular 1. Material: a_m 0.2, d_m 0.8, s_m 0.5 with s = 0. At P = 0 with n = (0,0,1):
// L = (0,0,1), n.L = 1, so the bracket is a_m*a_l + d_m*d_l + s_m*s_l = 0.04 + 0.8 + 0.5 = 1.34.
Light spotTestLight() {
  Light l;
  l.position = vec4(0, 0, 5, 1);
  l.ambient = vec4(0.2f, 0.2f, 0.2f, 1.0f);
  l.diffuse = vec4(1.0f);
  l.specular = vec4(1.0f);
  return l;
}
Material spotTestMaterial() {
  Material m;
  m.specular = vec4(0.5f, 0.5f, 0.5f, 1.0f);
  m.shininess = 0.0f;
  return m;
}

TEST(LightingSpot, Cutoff180IsNoSpot) {
  // Cutoff 180: spot = 1 whatever the direction and exponent, even pointing away: the bracket is
  // clamped 1.34 -> 1. Use a dimmer material so nothing clamps: d_m = 0.3, s_m = 0.2:
  // bracket = 0.04 + 0.3 + 0.2 = 0.54; with a_global 0 c = 0.54. A spot applied with
  // t = (-L).s = (0,0,-1).(0,0,1) = -1 would give 0.
  Light l = spotTestLight();
  l.spotDirection = vec3(0, 0, 1);
  l.spotExponent = 10.0f;
  l.spotCutoff = 180.0f;
  Material m = spotTestMaterial();
  m.diffuse = vec4(0.3f, 0.3f, 0.3f, 1.0f);
  m.specular = vec4(0.2f, 0.2f, 0.2f, 1.0f);
  LightingState st = oneLight(l);
  ASSERT_EQ(st.lights.size(), 1u);
  EXPECT_FALSE(st.lights[0].spot);
  LitColor c = shade(st, m, kOrigin, kUp);
  EXPECT_RGB(c.primary, 0.54f, 0.54f, 0.54f);
}

TEST(LightingSpot, InsideConeWithExponent) {
  // Spot direction (0,-1,-1) is normalized to (0,-1,-1)/sqrt2. t = (-L).s = (0,0,-1).s = 1/sqrt2.
  // Cutoff 60: cos = 0.5 <= t, inside. spot = t^2 = 0.5. c = a_m*a_global + 0.5 * 1.34
  // = 0.04 + 0.67 = 0.71 (the global term is not spotted).
  Scene s;
  Light l = spotTestLight();
  l.spotDirection = vec3(0, -1, -1);
  l.spotExponent = 2.0f;
  l.spotCutoff = 60.0f;
  LightingState st = oneLight(l, s);
  EXPECT_TRUE(st.lights[0].spot);
  EXPECT_NEAR(st.lights[0].cosCutoff, 0.5f, kTol);
  EXPECT_VEC3(st.lights[0].spotDirection, 0.0f, -kInvSqrt2, -kInvSqrt2);
  LitColor c = shade(st, spotTestMaterial(), kOrigin, kUp);
  EXPECT_RGB(c.primary, 0.71f, 0.71f, 0.71f);
}

TEST(LightingSpot, InsideConeExponentZeroIsFullLight) {
  // As above with exponent 0: spot = t^0 = 1; bracket 1.34 + 0.04 -> clamped to 1. Use a dim
  // light (all light colours 0.25): bracket = 0.2*0.25 + 0.8*0.25 + 0.5*0.25 = 0.375; c = 0.415.
  Scene s;
  Light l = spotTestLight();
  l.ambient = l.diffuse = l.specular = vec4(0.25f, 0.25f, 0.25f, 1.0f);
  l.spotDirection = vec3(0, -1, -1);
  l.spotExponent = 0.0f;
  l.spotCutoff = 60.0f;
  LitColor c = shade(oneLight(l, s), spotTestMaterial(), kOrigin, kUp);
  EXPECT_RGB(c.primary, 0.415f, 0.415f, 0.415f);
}

TEST(LightingSpot, OutsideConeRemovesAmbientToo) {
  // Same geometry, cutoff 30: cos 30 = 0.8660254 > t = 0.70710678: outside, spot = 0, and
  // att*spot multiplies the light's ambient as well. Only a_global*a_m = 0.04 remains
  // (the light's ambient would have added 0.2*0.2 = 0.04 more).
  Scene s;
  Light l = spotTestLight();
  l.spotDirection = vec3(0, -1, -1);
  l.spotExponent = 2.0f;
  l.spotCutoff = 30.0f;
  LitColor c = shade(oneLight(l, s), spotTestMaterial(), kOrigin, kUp);
  EXPECT_RGB(c.primary, 0.04f, 0.04f, 0.04f);
}

TEST(LightingSpot, OutsideConeOfOneLightKeepsTheOthers) {
  // Light A (spot, outside its cone as above) contributes nothing; light B (directional (0,0,1),
  // diffuse (0,0.5,0)) still adds d_m*d_l*n.L = 0.8*0.5 = 0.4 to green. c = (0.04, 0.44, 0.04).
  Scene s;
  Light a = spotTestLight();
  a.spotDirection = vec3(0, -1, -1);
  a.spotCutoff = 30.0f;
  Light b = blackLight(vec4(0, 0, 1, 0));
  b.diffuse = vec4(0.0f, 0.5f, 0.0f, 1.0f);
  s.lights = {a, b};
  LitColor c = shade(stateOf(s), spotTestMaterial(), kOrigin, kUp);
  EXPECT_RGB(c.primary, 0.04f, 0.44f, 0.04f);
}

TEST(LightingSpot, ConeOfNinetyDegreesIncludesItsBoundary) {
  // OpenGL 2.1 eq. 2.3: spot = t^e when t >= cos(cutoff). Cutoff 90: cos 90 = 0, so t = 0 is
  // inside. (Mesa's swtnl t_vb_lighttmp.h agrees: _CosCutoff is clamped to >= 0, skip only if
  // t < _CosCutoff. Mesa's ffvertex_prog, used by llvmpipe, uses SLT, i.e. t > cos, and excludes
  // the boundary: this test follows the spec.) Light at (0,0,1,1), spot direction (1,0,0),
  // P = 0: -L = (0,0,-1), t = 0 exactly. Exponent 0: spot = 0^0 = 1.
  // c = a_global*a_m + a_m*a_l + d_m*d_l*n.L = 0.04 + 0.2*0.2 + 0.8*0.5*1 = 0.48.
  Scene s;
  Light l = blackLight(vec4(0, 0, 1, 1));
  l.ambient = vec4(0.2f, 0.2f, 0.2f, 1.0f);
  l.diffuse = vec4(0.5f, 0.5f, 0.5f, 1.0f);
  l.spotDirection = vec3(1, 0, 0);
  l.spotExponent = 0.0f;
  l.spotCutoff = 90.0f;
  LitColor c = shade(oneLight(l, s), Material{}, kOrigin, kUp);
  EXPECT_RGB(c.primary, 0.48f, 0.48f, 0.48f);
}

TEST(LightingSpot, SpotOnDirectionalLight) {
  // Directional light (0,0,1,0): L = (0,0,1) everywhere, -L = (0,0,-1). Spot direction (0,1,-1)
  // -> (0,1,-1)/sqrt2: t = 1/sqrt2 = 0.70710678 (the same for every point).
  // Cutoff 50: cos 50 = 0.64278761 <= t: inside; exponent 2: spot = 0.5.
  // c = a_global*a_m + 0.5 * d_m*d_l*n.L = 0.04 + 0.5*0.8 = 0.44.
  Scene s;
  Light l = blackLight(vec4(0, 0, 1, 0));
  l.diffuse = vec4(1.0f);
  l.spotDirection = vec3(0, 1, -1);
  l.spotExponent = 2.0f;
  l.spotCutoff = 50.0f;
  LitColor c = shade(oneLight(l, s), Material{}, vec3(3, 4, -10), kUp);
  EXPECT_RGB(c.primary, 0.44f, 0.44f, 0.44f);
  // Cutoff 40: cos 40 = 0.76604444 > t: outside; only the global 0.04 remains.
  l.spotCutoff = 40.0f;
  LitColor outside = shade(oneLight(l, s), Material{}, vec3(-3, 1, -2), kUp);
  EXPECT_RGB(outside.primary, 0.04f, 0.04f, 0.04f);
}

// ---------------------------------------------------------------------------------------------
// Attenuation (eq. 2.2) and homogeneous positions.

// Light at distance 4 from P: light (1,2,7,1), P = (1,2,3), L = (0,0,1), n.L = 1. Diffuse only:
// d_m*d_l = 0.8, so c = 0.8 * att.
float attenuatedDiffuse(const vec3& k, const vec4& position = vec4(1, 2, 7, 1)) {
  Light l = blackLight(position);
  l.diffuse = vec4(1.0f);
  l.attenuation = k;
  Material m = blackMaterial();
  m.diffuse = vec4(0.8f, 0.8f, 0.8f, 1.0f);
  return shade(oneLight(l), m, vec3(1, 2, 3), kUp).primary.r;
}

TEST(LightingAttenuation, Constant) {
  // k = (2,0,0): att = 1/2; c = 0.8/2 = 0.4.
  EXPECT_NEAR(attenuatedDiffuse(vec3(2, 0, 0)), 0.4f, kTol);
}

TEST(LightingAttenuation, Linear) {
  // k = (0,1,0): att = 1/(1*d) = 1/4; c = 0.2.
  EXPECT_NEAR(attenuatedDiffuse(vec3(0, 1, 0)), 0.2f, kTol);
}

TEST(LightingAttenuation, Quadratic) {
  // k = (0,0,1): att = 1/d^2 = 1/16; c = 0.05.
  EXPECT_NEAR(attenuatedDiffuse(vec3(0, 0, 1)), 0.05f, kTol);
}

TEST(LightingAttenuation, AllThree) {
  // k = (1, 0.5, 0.25): 1 + 0.5*4 + 0.25*16 = 1 + 2 + 4 = 7; c = 0.8/7 = 0.11428571.
  EXPECT_NEAR(attenuatedDiffuse(vec3(1, 0.5f, 0.25f)), 0.114286f, kTol);
}

TEST(LightingAttenuation, MultipliesAmbientDiffuseAndSpecular) {
  // k = (1, 0.5, 0.25) at d = 4: att = 1/7. Bracket = a_m*a_l + d_m*d_l*n.L + s_m*s_l*1
  // = 0.2*0.7 + 0.8*1 + 0.5*1 = 0.14 + 0.8 + 0.5 = 1.44 (s = 0). c = 1.44/7 = 0.20571429.
  // The global term is not attenuated: with a_global = 0.2, c = 0.04 + 0.20571429 = 0.24571429.
  Scene s;
  Light l;
  l.position = vec4(1, 2, 7, 1);
  l.ambient = vec4(0.7f, 0.7f, 0.7f, 1.0f);
  l.attenuation = vec3(1, 0.5f, 0.25f);
  Material m;
  m.specular = vec4(0.5f, 0.5f, 0.5f, 1.0f);
  LitColor c = shade(oneLight(l, s), m, vec3(1, 2, 3), kUp);
  EXPECT_RGB(c.primary, 0.245714f, 0.245714f, 0.245714f);
}

TEST(LightingAttenuation, NoneForDirectionalLights) {
  // w = 0: att = 1 whatever k. Position (0,0,4,0) is a direction: L = (0,0,1), n.L = 1;
  // c = 0.8 (not 0.8/16 as quadratic attenuation "at distance 4" would give).
  EXPECT_NEAR(attenuatedDiffuse(vec3(0, 0, 1), vec4(0, 0, 4, 0)), 0.8f, kTol);
  EXPECT_NEAR(attenuatedDiffuse(vec3(3, 2, 1), vec4(0, 0, 4, 0)), 0.8f, kTol);
  // The derived flag: only a positional light with k != (1,0,0) is attenuated.
  Light l;
  l.attenuation = vec3(0, 0, 1);
  l.position = vec4(0, 0, 4, 0);
  EXPECT_FALSE(resolveLight(l, glm::mat4(1.0f)).attenuated);
  l.position = vec4(0, 0, 4, 1);
  EXPECT_TRUE(resolveLight(l, glm::mat4(1.0f)).attenuated);
  l.attenuation = vec3(1, 0, 0);
  EXPECT_FALSE(resolveLight(l, glm::mat4(1.0f)).attenuated);
}

TEST(LightingAttenuation, HomogeneousPositionDividedByW) {
  // Position (2,0,10,2) is the point (1,0,5). P = (1,0,0): P->light = (0,0,5), d = 5, L = (0,0,1).
  // Linear attenuation k = (0,1,0): att = 1/5. c = 0.8 * 1 * 0.2 = 0.16.
  // (Without the division: light at (2,0,10), d = |(1,0,10)| = 10.05, n.L = 0.995, c = 0.079.)
  Light l = blackLight(vec4(2, 0, 10, 2));
  l.diffuse = vec4(1.0f);
  l.attenuation = vec3(0, 1, 0);
  LightingState st = oneLight(l);
  ASSERT_EQ(st.lights.size(), 1u);
  EXPECT_FALSE(st.lights[0].directional);
  EXPECT_VEC3(st.lights[0].position, 1.0f, 0.0f, 5.0f);
  Material m = blackMaterial();
  m.diffuse = vec4(0.8f, 0.8f, 0.8f, 1.0f);
  LitColor c = shade(st, m, vec3(1, 0, 0), kUp);
  EXPECT_RGB(c.primary, 0.16f, 0.16f, 0.16f);
}

TEST(LightingAttenuation, SeparateSpecularIsAttenuatedToo) {
  // As MultipliesAmbientDiffuseAndSpecular with a_global = 0 and separate specular:
  // primary = (0.14 + 0.8)/7 = 0.13428571, secondary = 0.5/7 = 0.07142857.
  Scene s = darkScene();
  s.lightModel.colorControl = ColorControl::SeparateSpecular;
  Light l;
  l.position = vec4(1, 2, 7, 1);
  l.ambient = vec4(0.7f, 0.7f, 0.7f, 1.0f);
  l.attenuation = vec3(1, 0.5f, 0.25f);
  Material m;
  m.specular = vec4(0.5f, 0.5f, 0.5f, 1.0f);
  LitColor c = shade(oneLight(l, s), m, vec3(1, 2, 3), kUp);
  EXPECT_RGB(c.primary, 0.134286f, 0.134286f, 0.134286f);
  EXPECT_RGB(c.secondary, 0.071429f, 0.071429f, 0.071429f);
}

// ---------------------------------------------------------------------------------------------
// Alpha, clamping, colour sum.

TEST(LightingColor, AlphaIsDiffuseAlpha) {
  // §2.14.1: the result's alpha is d_m's alpha (0.3), whatever the other alphas and the lights.
  Scene s;
  Light l;  // white directional light along +z
  l.ambient = vec4(0.5f, 0.5f, 0.5f, 0.2f);
  s.lights = {l};
  Material m;
  m.ambient.a = 0.9f;
  m.emission.a = 0.5f;
  m.specular.a = 0.7f;
  m.diffuse.a = 0.3f;
  LitColor c = shade(stateOf(s), m, kOrigin, kUp);
  EXPECT_NEAR(c.primary.a, 0.3f, kTol);
  // Facing away (no diffuse contribution) the alpha is still d_m's.
  LitColor away = shade(stateOf(s), m, kOrigin, vec3(0, 0, -1));
  EXPECT_NEAR(away.primary.a, 0.3f, kTol);
  EXPECT_NEAR(combine(c).a, 0.3f, kTol);
}

TEST(LightingColor, EachChannelClampedToUnitRange) {
  // e_m = 0.2; light diffuse (-1, 0, 2) (GL puts no range on colours) and d_m = 0.8, n.L = 1:
  // c = (0.2 - 0.8, 0.2 + 0, 0.2 + 1.6) = (-0.6, 0.2, 1.8) -> clamped (0, 0.2, 1).
  Light l = blackLight(vec4(0, 0, 1, 0));
  l.diffuse = vec4(-1.0f, 0.0f, 2.0f, 1.0f);
  Material m = blackMaterial();
  m.emission = vec4(0.2f, 0.2f, 0.2f, 1.0f);
  m.diffuse = vec4(0.8f, 0.8f, 0.8f, 1.0f);
  LitColor c = shade(oneLight(l), m, kOrigin, kUp);
  EXPECT_RGB(c.primary, 0.0f, 0.2f, 1.0f);
}

TEST(LightingColor, SingleColorHasZeroSecondary) {
  // Single colour: the specular goes into primary. d: 0.8*n.L(1) = 0.8 * 0.5 (light) = 0.4;
  // spec s_m*s_l = 0.25*1 (s = 0) = 0.25; primary = 0.65, secondary = 0.
  Light l = blackLight(vec4(0, 0, 1, 0));
  l.diffuse = vec4(0.5f, 0.5f, 0.5f, 1.0f);
  l.specular = vec4(1.0f);
  Material m = blackMaterial();
  m.diffuse = vec4(0.8f, 0.8f, 0.8f, 1.0f);
  m.specular = vec4(0.25f, 0.25f, 0.25f, 1.0f);
  LitColor c = shade(oneLight(l), m, kOrigin, kUp);
  EXPECT_RGB(c.primary, 0.65f, 0.65f, 0.65f);
  EXPECT_RGB(c.secondary, 0.0f, 0.0f, 0.0f);
}

TEST(LightingColor, SeparateSpecularSplitsAndClampsEachColour) {
  // Separate specular: primary = e_m + ambient + diffuse, secondary = specular, each clamped.
  // Light diffuse (-1, 0.5, 2), specular (0.6, 1.5, 0.2); d_m = 0.5, s_m = 1, s = 0, n.L = 1.
  // primary   = (-0.5, 0.25, 1.0) -> (0, 0.25, 1)
  // secondary = ( 0.6, 1.5,  0.2) -> (0.6, 1, 0.2)
  // combine   = clamp(primary + secondary) = (0.6, 1.25, 1.2) -> (0.6, 1, 1).
  // (Single colour would give clamp(-0.5+0.6, 0.25+1.5, 1+0.2) = (0.1, 1, 1): red differs.)
  Scene s = darkScene();
  s.lightModel.colorControl = ColorControl::SeparateSpecular;
  Light l = blackLight(vec4(0, 0, 1, 0));
  l.diffuse = vec4(-1.0f, 0.5f, 2.0f, 1.0f);
  l.specular = vec4(0.6f, 1.5f, 0.2f, 1.0f);
  Material m = blackMaterial();
  m.diffuse = vec4(0.5f, 0.5f, 0.5f, 0.75f);
  m.specular = vec4(1.0f);
  LitColor c = shade(oneLight(l, s), m, kOrigin, kUp);
  EXPECT_RGB(c.primary, 0.0f, 0.25f, 1.0f);
  EXPECT_RGB(c.secondary, 0.6f, 1.0f, 0.2f);
  EXPECT_NEAR(c.primary.a, 0.75f, kTol);
  vec4 sum = combine(c);
  EXPECT_RGB(sum, 0.6f, 1.0f, 1.0f);
  EXPECT_NEAR(sum.a, 0.75f, kTol);

  s.lightModel.colorControl = ColorControl::Single;
  LitColor single = shade(oneLight(l, s), m, kOrigin, kUp);
  EXPECT_RGB(single.primary, 0.1f, 1.0f, 1.0f);
  EXPECT_RGB(combine(single), 0.1f, 1.0f, 1.0f);
}

TEST(LightingColor, SeparateSpecularHasNoHighlightFacingAway) {
  // n.L < 0: f = 0, so the secondary colour is 0 even with s = 0; primary keeps a_m*a_l = 0.2*1.
  Scene s = darkScene();
  s.lightModel.colorControl = ColorControl::SeparateSpecular;
  Light l = blackLight(vec4(0, 0, 1, 0));
  l.ambient = vec4(1.0f);
  l.specular = vec4(1.0f);
  Material m;
  m.specular = vec4(1.0f);
  LitColor c = shade(oneLight(l, s), m, kOrigin, vec3(0, 0, -1));
  EXPECT_RGB(c.primary, 0.2f, 0.2f, 0.2f);
  EXPECT_RGB(c.secondary, 0.0f, 0.0f, 0.0f);
}

TEST(LightingColor, CombineAddsRgbClampsAndIgnoresSecondaryAlpha) {
  // (0.5,0.7,0.2) + (0.3,0.6,0.1) = (0.8, 1.3, 0.3) -> (0.8, 1, 0.3); alpha = primary's 0.4.
  LitColor c;
  c.primary = vec4(0.5f, 0.7f, 0.2f, 0.4f);
  c.secondary = vec4(0.3f, 0.6f, 0.1f, 0.9f);
  vec4 sum = combine(c);
  EXPECT_RGB(sum, 0.8f, 1.0f, 0.3f);
  EXPECT_NEAR(sum.a, 0.4f, kTol);
}

TEST(LightingColor, TwoSidedIsTheCallersJob) {
  // A back face: its front normal (0,0,-1) faces away from the light L = (0,0,1). The caller
  // passes -n = (0,0,1) and the back material: a_m = 0.1, d_m = (0.2,0.4,0.6,0.5).
  // c = a_global*a_m + d_m*d_l*n.L = 0.2*0.1 + (0.2,0.4,0.6)*1 = (0.22, 0.42, 0.62); alpha 0.5.
  Scene s;
  s.lightModel.twoSide = true;
  Light l = blackLight(vec4(0, 0, 1, 0));
  l.diffuse = vec4(1.0f);
  s.lights = {l};
  LightingState st = stateOf(s);
  EXPECT_TRUE(st.model.twoSide);
  Material back = blackMaterial();
  back.ambient = vec4(0.1f, 0.1f, 0.1f, 1.0f);
  back.diffuse = vec4(0.2f, 0.4f, 0.6f, 0.5f);
  const vec3 nFront(0, 0, -1);
  LitColor c = shade(st, back, kOrigin, -nFront);
  EXPECT_RGB(c.primary, 0.22f, 0.42f, 0.62f);
  EXPECT_NEAR(c.primary.a, 0.5f, kTol);
  // shade() itself never flips: the front material with the unflipped normal gets only the
  // global ambient 0.2*0.2 = 0.04 (n.L = -1), even though twoSide is on.
  LitColor front = shade(st, Material{}, kOrigin, nFront);
  EXPECT_RGB(front.primary, 0.04f, 0.04f, 0.04f);
}

TEST(LightingColor, PreparedMaterialMatchesProducts) {
  // prepareMaterial: sceneColor = e_m + a_m*a_global = (0.1,0.2,0.3) + (0.5,0.5,0.5)*(0.2,0.4,0.6)
  // = (0.2, 0.4, 0.6); products a_m*a_l = 0.5*(1,0,0.5), d_m*d_l = (0.8,0.6,0.4)*0.5,
  // s_m*s_l = (1,1,1)*(0.3,0.2,0.1); alpha 0.6, shininess 7.
  Scene s;
  s.lightModel.ambient = vec4(0.2f, 0.4f, 0.6f, 1.0f);
  Light l;
  l.ambient = vec4(1.0f, 0.0f, 0.5f, 1.0f);
  l.diffuse = vec4(0.5f, 0.5f, 0.5f, 1.0f);
  l.specular = vec4(0.3f, 0.2f, 0.1f, 1.0f);
  s.lights = {l};
  Material m;
  m.emission = vec4(0.1f, 0.2f, 0.3f, 1.0f);
  m.ambient = vec4(0.5f, 0.5f, 0.5f, 1.0f);
  m.diffuse = vec4(0.8f, 0.6f, 0.4f, 0.6f);
  m.specular = vec4(1.0f);
  m.shininess = 7.0f;
  PreparedMaterial pm = prepareMaterial(stateOf(s), m);
  EXPECT_VEC3(pm.sceneColor, 0.2f, 0.4f, 0.6f);
  EXPECT_NEAR(pm.alpha, 0.6f, kTol);
  EXPECT_NEAR(pm.shininess, 7.0f, kTol);
  ASSERT_EQ(pm.products.size(), 1u);
  EXPECT_VEC3(pm.products[0].ambient, 0.5f, 0.0f, 0.25f);
  EXPECT_VEC3(pm.products[0].diffuse, 0.4f, 0.3f, 0.2f);
  EXPECT_VEC3(pm.products[0].specular, 0.3f, 0.2f, 0.1f);
}

TEST(LightingEdge, BacklitHalfVectorOfZeroLengthIsFinite) {
  // Directional L = (0,0,-1) (the light is behind the surface, shining at the viewer) and the
  // infinite viewer V = (0,0,1): L + V = 0 and h is undefined. With n = (0,0,-1), n.L = 1 > 0.
  // Mesa's NORMALIZE_3FV leaves a zero vector zero, so n⊙h = 0 and, for s = 10, no highlight:
  // c = a_global*a_m + d_m*d_l = 0.04 + 0.8 = 0.84, and in any case a finite number.
  Scene s;
  Light l;
  l.position = vec4(0, 0, -1, 0);
  s.lights = {l};
  Material m;
  m.specular = vec4(1.0f);
  m.shininess = 10.0f;
  LitColor c = shade(stateOf(s), m, vec3(0, 0, -3), vec3(0, 0, -1));
  EXPECT_TRUE(std::isfinite(c.primary.r) && std::isfinite(c.primary.g) && std::isfinite(c.primary.b));
  EXPECT_RGB(c.primary, 0.84f, 0.84f, 0.84f);
}

// ---------------------------------------------------------------------------------------------
// Building the lighting state: enabled lights, frames, transforms.

TEST(LightingSetup, DisabledLightsAreSkipped) {
  // Three lights, the middle one disabled: two eye lights remain, in order (diffuse 0.1 then 0.3).
  // Shading (n.L = 1, d_m = 1, a_global = 0): c = 0.1 + 0.3 = 0.4 (0.6 if the disabled 0.2 counted).
  Scene s = darkScene();
  s.render.reflection = Reflection::Phong;
  s.lightModel.localViewer = true;
  Light a = blackLight(vec4(0, 0, 1, 0));
  a.diffuse = vec4(0.1f, 0.1f, 0.1f, 1.0f);
  Light b = a;
  b.diffuse = vec4(0.2f, 0.2f, 0.2f, 1.0f);
  b.enabled = false;
  Light c = a;
  c.diffuse = vec4(0.3f, 0.3f, 0.3f, 1.0f);
  s.lights = {a, b, c};
  LightingState st = stateOf(s);
  ASSERT_EQ(st.lights.size(), 2u);
  EXPECT_NEAR(st.lights[0].diffuse.r, 0.1f, kTol);
  EXPECT_NEAR(st.lights[1].diffuse.r, 0.3f, kTol);
  EXPECT_EQ(st.reflection, Reflection::Phong);
  EXPECT_TRUE(st.model.localViewer);
  Material m = blackMaterial();
  m.diffuse = vec4(1.0f);
  LitColor col = shade(st, m, vec3(0, 0, -2), kUp);
  EXPECT_RGB(col.primary, 0.4f, 0.4f, 0.4f);
}

TEST(LightingSetup, AllLightsDisabledLeavesOnlySceneColor) {
  // No enabled light: c = a_global*a_m = 0.2*0.2 = 0.04.
  Scene s;
  Light l;
  l.enabled = false;
  s.lights = {l, l};
  LightingState st = stateOf(s);
  EXPECT_TRUE(st.lights.empty());
  EXPECT_RGB(shade(st, Material{}, kOrigin, kUp).primary, 0.04f, 0.04f, 0.04f);
}

TEST(LightingFrames, DirectionalLightDerivedValues) {
  // Position (0,3,3,0): direction (0,1,1)/sqrt2; halfInfinite = normalize(L + (0,0,1))
  // = normalize(0, 0.70710678, 1.70710678) = (0, sin 22.5, cos 22.5) = (0, 0.38268343, 0.92387953).
  Light l;
  l.position = vec4(0, 3, 3, 0);
  EyeLight e = resolveLight(l, glm::mat4(1.0f));
  EXPECT_TRUE(e.directional);
  EXPECT_VEC3(e.position, 0.0f, kInvSqrt2, kInvSqrt2);
  EXPECT_VEC3(e.halfInfinite, 0.0f, 0.382683f, 0.923880f);
  EXPECT_FALSE(e.spot);
  EXPECT_FALSE(e.attenuated);
}

TEST(LightingFrames, EyeFrameIgnoresEyeFromWorld) {
  // Eye frame: the light is specified under an identity modelview; eyeFromWorld must not apply.
  glm::mat4 eyeFromWorld = glm::translate(glm::mat4(1.0f), vec3(10, 0, 0));
  eyeFromWorld = glm::rotate(eyeFromWorld, glm::radians(90.0f), vec3(0, 1, 0));
  Light l;
  l.frame = LightFrame::Eye;
  l.position = vec4(1, 2, 3, 1);
  l.spotDirection = vec3(0, 0, -2);
  l.spotCutoff = 45.0f;
  EyeLight e = resolveLight(l, eyeFromWorld);
  EXPECT_FALSE(e.directional);
  EXPECT_VEC3(e.position, 1.0f, 2.0f, 3.0f);
  EXPECT_VEC3(e.spotDirection, 0.0f, 0.0f, -1.0f);  // normalized, not rotated
}

TEST(LightingFrames, WorldFrameAppliesEyeFromWorld) {
  // eyeFromWorld = T(0,0,-5) * Ry(90). Ry(90) maps x -> -z, z -> x (x' = x cos + z sin,
  // z' = -x sin + z cos).
  // Position (1,0,0,1) -> Ry: (0,0,-1) -> T: (0,0,-6).
  // Spot direction (1,0,0) -> upper 3x3 only: (0,0,-1) (the translation must not move it).
  glm::mat4 eyeFromWorld = glm::translate(glm::mat4(1.0f), vec3(0, 0, -5));
  eyeFromWorld = glm::rotate(eyeFromWorld, glm::radians(90.0f), vec3(0, 1, 0));
  Light l;
  l.frame = LightFrame::World;
  l.position = vec4(1, 0, 0, 1);
  l.spotDirection = vec3(1, 0, 0);
  l.spotCutoff = 45.0f;
  EyeLight e = resolveLight(l, eyeFromWorld);
  EXPECT_FALSE(e.directional);
  EXPECT_VEC3(e.position, 0.0f, 0.0f, -6.0f);
  EXPECT_VEC3(e.spotDirection, 0.0f, 0.0f, -1.0f);

  // A world directional light (0,1,1,0) is rotated but not translated: Ry(90) keeps y and maps z
  // to x: (1,1,0)/sqrt2.
  Light d;
  d.frame = LightFrame::World;
  d.position = vec4(0, 1, 1, 0);
  EyeLight ed = resolveLight(d, eyeFromWorld);
  EXPECT_TRUE(ed.directional);
  EXPECT_VEC3(ed.position, kInvSqrt2, kInvSqrt2, 0.0f);
}

TEST(LightingFrames, WorldFrameThroughMakeLightingStateAndShade) {
  // Camera-like eyeFromWorld = T(0,0,-5) (eye at (0,0,5) looking down -z). A world light at
  // (0,0,3,1) lands at eye (0,0,-2); the world origin at eye P = (0,0,-5): d = 3, L = (0,0,1).
  // Linear attenuation 1/d = 1/3; d_m*d_l = 0.9: c = 0.3. The same light in the eye frame sits at
  // eye (0,0,3): d = 8, c = 0.9/8 = 0.1125.
  glm::mat4 eyeFromWorld = glm::translate(glm::mat4(1.0f), vec3(0, 0, -5));
  Scene s = darkScene();
  Light l = blackLight(vec4(0, 0, 3, 1));
  l.frame = LightFrame::World;
  l.diffuse = vec4(1.0f);
  l.attenuation = vec3(0, 1, 0);
  s.lights = {l};
  Material m = blackMaterial();
  m.diffuse = vec4(0.9f, 0.9f, 0.9f, 1.0f);
  LightingState st = makeLightingState(s, eyeFromWorld);
  ASSERT_EQ(st.lights.size(), 1u);
  EXPECT_VEC3(st.lights[0].position, 0.0f, 0.0f, -2.0f);
  EXPECT_RGB(shade(st, m, vec3(0, 0, -5), kUp).primary, 0.3f, 0.3f, 0.3f);

  s.lights[0].frame = LightFrame::Eye;
  LightingState se = makeLightingState(s, eyeFromWorld);
  EXPECT_RGB(shade(se, m, vec3(0, 0, -5), kUp).primary, 0.1125f, 0.1125f, 0.1125f);
}

TEST(LightingFrames, TransformAppliedWithinTheFrame) {
  // World frame: eye position = eyeFromWorld * transform * position (the ops come after the
  // viewing transform on the modelview stack). eyeFromWorld = Ry(90), transform = T(1,0,0),
  // position (0,0,0,1): T gives (1,0,0), then Ry: (0,0,-1).
  // (The other order, transform * eyeFromWorld, would give (1,0,0).)
  glm::mat4 eyeFromWorld = glm::rotate(glm::mat4(1.0f), glm::radians(90.0f), vec3(0, 1, 0));
  Light l;
  l.frame = LightFrame::World;
  l.position = vec4(0, 0, 0, 1);
  l.transform = glm::translate(glm::mat4(1.0f), vec3(1, 0, 0));
  EyeLight e = resolveLight(l, eyeFromWorld);
  EXPECT_VEC3(e.position, 0.0f, 0.0f, -1.0f);
}

TEST(LightingFrames, TransformInEyeFrame) {
  // Eye frame: eye position = transform * position, eyeFromWorld ignored.
  // transform = T(2,0,0) * Rz(90); Rz(90) maps x -> y, y -> -x. Position (1,0,0,1): Rz -> (0,1,0),
  // T -> (2,1,0). Spot direction (1,0,0): the upper 3x3 (Rz) only -> (0,1,0).
  // Directional (0,1,0,0) -> Rz -> (-1,0,0), T ignored (w = 0).
  glm::mat4 eyeFromWorld = glm::translate(glm::mat4(1.0f), vec3(0, 0, -5));
  glm::mat4 t = glm::translate(glm::mat4(1.0f), vec3(2, 0, 0));
  t = glm::rotate(t, glm::radians(90.0f), vec3(0, 0, 1));
  Light l;
  l.frame = LightFrame::Eye;
  l.position = vec4(1, 0, 0, 1);
  l.transform = t;
  l.spotDirection = vec3(1, 0, 0);
  l.spotCutoff = 20.0f;
  EyeLight e = resolveLight(l, eyeFromWorld);
  EXPECT_VEC3(e.position, 2.0f, 1.0f, 0.0f);
  EXPECT_VEC3(e.spotDirection, 0.0f, 1.0f, 0.0f);

  l.position = vec4(0, 1, 0, 0);
  EyeLight d = resolveLight(l, eyeFromWorld);
  EXPECT_TRUE(d.directional);
  EXPECT_VEC3(d.position, -1.0f, 0.0f, 0.0f);
}

TEST(LightingFrames, WorldSpotDirectionUsesUpperThreeByThreeAndNormalizes) {
  // eyeFromWorld = T(3,4,5) * S(2,2,2): the spot direction (0,0,-1) -> 3x3 -> (0,0,-2) ->
  // normalized (0,0,-1). Had the translation leaked in (as for a point, w = 1), it would be
  // (3,4,3)/|.|. Position (0,0,0,2) (w = 2): M*(0,0,0,2) = (2*3, 2*4, 2*5, 2) -> divided by w (3,4,5).
  glm::mat4 eyeFromWorld = glm::translate(glm::mat4(1.0f), vec3(3, 4, 5));
  eyeFromWorld = glm::scale(eyeFromWorld, vec3(2, 2, 2));
  Light l;
  l.frame = LightFrame::World;
  l.position = vec4(0, 0, 0, 2);
  l.spotDirection = vec3(0, 0, -1);
  l.spotCutoff = 30.0f;
  EyeLight e = resolveLight(l, eyeFromWorld);
  EXPECT_VEC3(e.spotDirection, 0.0f, 0.0f, -1.0f);
  EXPECT_VEC3(e.position, 3.0f, 4.0f, 5.0f);
  EXPECT_NEAR(e.cosCutoff, 0.866025f, kTol);  // cos 30
}

// ---------------------------------------------------------------------------------------------
// The normal matrix (§2.11.3).

TEST(LightingNormalMatrix, NonUniformScale) {
  // M = S(2,1,1): inverse transpose = diag(0.5, 1, 1). n = (1,1,0)/sqrt2 -> (0.5,1,0)/sqrt2,
  // direction (0.5,1,0)/|(0.5,1,0)| = (0.5,1,0)/1.11803399 = (0.44721360, 0.89442719, 0).
  // (Transforming by M itself would give (2,1,0) direction (0.894427, 0.447214, 0).)
  glm::mat3 nm = normalMatrix(glm::scale(glm::mat4(1.0f), vec3(2, 1, 1)));
  vec3 n = glm::normalize(nm * vec3(kInvSqrt2, kInvSqrt2, 0.0f));
  EXPECT_VEC3(n, 0.447214f, 0.894427f, 0.0f);
  // Unnormalized: exactly diag(0.5, 1, 1) applied, (0.5,1,0)/sqrt2 = (0.353553, 0.707107, 0).
  EXPECT_VEC3(nm * vec3(kInvSqrt2, kInvSqrt2, 0.0f), 0.353553f, 0.707107f, 0.0f);
}

TEST(LightingNormalMatrix, RotationTimesScaleIgnoresTranslation) {
  // M = T(5,6,7) * Rz(90) * S(2,1,1). Upper 3x3 A = R S; (A^-1)^T = R^-T S^-T = R S^-1 since R is
  // orthogonal and S diagonal. Rz(90): (x,y,z) -> (-y,x,z).
  // Columns: N e_x = R (0.5,0,0) = (0,0.5,0); N e_y = R (0,1,0) = (-1,0,0); N e_z = (0,0,1).
  // (Plain inverse S^-1 R^T would give N e_x = (0,-1,0); plain A gives A e_x = (0,2,0).)
  glm::mat4 m = glm::translate(glm::mat4(1.0f), vec3(5, 6, 7));
  m = glm::rotate(m, glm::radians(90.0f), vec3(0, 0, 1));
  m = glm::scale(m, vec3(2, 1, 1));
  glm::mat3 nm = normalMatrix(m);
  EXPECT_VEC3(nm[0], 0.0f, 0.5f, 0.0f);
  EXPECT_VEC3(nm[1], -1.0f, 0.0f, 0.0f);
  EXPECT_VEC3(nm[2], 0.0f, 0.0f, 1.0f);
  // n = (1,1,0)/sqrt2 -> R (0.5,1,0)/sqrt2 = (-1, 0.5, 0)/sqrt2 -> normalized (-0.894427, 0.447214, 0).
  vec3 n = glm::normalize(nm * vec3(kInvSqrt2, kInvSqrt2, 0.0f));
  EXPECT_VEC3(n, -0.894427f, 0.447214f, 0.0f);
}

TEST(LightingNormalMatrix, ShearKeepsNormalPerpendicularToSurface) {
  // Shear M: x' = x + y (column-major: column 1 = (1,1,0)). Points (x,0,z) map to themselves, so
  // the plane y = 0 maps to itself and its normal must stay (0,1,0). The plane x = 0 (normal
  // (1,0,0)) holds (0,y,z) -> (y,y,z): the plane x' = y', normal direction (1,-1,0).
  // A = [[1,1,0],[0,1,0],[0,0,1]] (rows); A^-1 = [[1,-1,0],[0,1,0],[0,0,1]];
  // A^-T = [[1,0,0],[-1,1,0],[0,0,1]]: A^-T (0,1,0) = (0,1,0); A^-T (1,0,0) = (1,-1,0).
  glm::mat4 m(1.0f);
  m[1][0] = 1.0f;  // column 1, row 0: x' += y
  glm::mat3 nm = normalMatrix(m);
  EXPECT_VEC3(nm * vec3(0, 1, 0), 0.0f, 1.0f, 0.0f);
  EXPECT_VEC3(nm * vec3(1, 0, 0), 1.0f, -1.0f, 0.0f);
}

}  // namespace
}  // namespace glint
