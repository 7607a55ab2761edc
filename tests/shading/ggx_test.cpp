// Cook-Torrance GGX against values computed by hand (../shared/reference/reflectance-models.md's
// check value, and two more worked out from its formulas in double precision).
#include "shading/ggx.h"

#include <gtest/gtest.h>

#include <cmath>

namespace glint {
namespace {

constexpr float kPi = 3.14159265358979323846f;

TEST(Ggx, ReferenceCheckValueHeadOn) {
  // N = V = L: n.h = 1, so D = 1 / (pi alpha^2) = 1 / (pi 0.0625) = 5.0930; G = 1; F = F0 = 0.04.
  // red = 0.96 * 0.8 / pi + 5.0930 * 0.04 / (4 + 1e-4) = 0.29539.
  const GgxTerms t = ggx({{0.8f, 0.3f, 0.2f}, 0.0f, 0.5f}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}, glm::vec3(1.0f));
  EXPECT_NEAR(t.d, 1.0f / (kPi * 0.0625f), 1e-4f);
  EXPECT_NEAR(t.g, 1.0f, 1e-6f);
  EXPECT_NEAR(t.f.r, 0.04f, 1e-6f);
  EXPECT_NEAR(t.radiance.r, 0.2953903f, 2e-6f);
  EXPECT_NEAR(t.radiance.g, 0.1426016f, 2e-6f);
  EXPECT_NEAR(t.radiance.b, 0.1120438f, 2e-6f);
}

TEST(Ggx, MirrorGeometryOffNormal) {
  // V = (0, 0.6, 0.8), L = (0, -0.6, 0.8): H = N, h.v = 0.8, n.v = n.l = 0.8.
  // k = 0.28125, G1(0.8) = 0.8 / (0.8 * 0.71875 + 0.28125) = 0.934307, G = 0.872929;
  // F = 0.04 + 0.96 * 0.2^5 = 0.0403072; red = ((1 - F) 0.8 / pi + D G F / (4 * 0.64 + 1e-4)) * 0.8 = 0.251504.
  const GgxTerms t = ggx({{0.8f, 0.3f, 0.2f}, 0.0f, 0.5f}, {0, 0, 1}, {0, 0.6f, 0.8f}, {0, -0.6f, 0.8f}, glm::vec3(1.0f));
  EXPECT_NEAR(t.g, 0.8729288f, 1e-6f);
  EXPECT_NEAR(t.f.r, 0.0403072f, 1e-6f);
  EXPECT_NEAR(t.radiance.r, 0.2515040f, 2e-6f);
  EXPECT_NEAR(t.radiance.g, 0.1293121f, 2e-6f);
  EXPECT_NEAR(t.radiance.b, 0.1048737f, 2e-6f);
}

TEST(Ggx, MetalTintsItsHighlightAndHasNoDiffuse) {
  // Metallic 1, roughness 0.3, C = (0.9, 0.6, 0.2), V = (0.6, 0, 0.8), L = N, incoming 2:
  // F0 = C; H = normalize(0.6, 0, 1.8); D = 0.223984, G = 0.949837; red 0.119667, green 0.079778, blue 0.026593.
  const GgxTerms t = ggx({{0.9f, 0.6f, 0.2f}, 1.0f, 0.3f}, {0, 0, 1}, {0.6f, 0, 0.8f}, {0, 0, 1}, glm::vec3(2.0f));
  EXPECT_EQ(t.diffuse, glm::vec3(0.0f));
  EXPECT_NEAR(t.d, 0.2239838f, 2e-6f);
  EXPECT_NEAR(t.g, 0.9498367f, 1e-6f);
  EXPECT_NEAR(t.radiance.r, 0.1196671f, 2e-6f);
  EXPECT_NEAR(t.radiance.g, 0.0797781f, 2e-6f);
  EXPECT_NEAR(t.radiance.b, 0.0265927f, 2e-6f);
}

TEST(Ggx, NothingFromALightBehind) {
  const GgxSurface s{{0.8f, 0.3f, 0.2f}, 0.0f, 0.5f};
  EXPECT_EQ(ggx(s, {0, 0, 1}, {0, 0, 1}, {0, 0.6f, -0.8f}, glm::vec3(1.0f)).radiance, glm::vec3(0.0f));
}

TEST(Ggx, SeenFromBehindKeepsOnlyTheDiffuseTerm) {
  // V = (0, 0.6, -0.8), L = N: n.v clamps to 0, so G = 0 and the specular term is 0. H = normalize(0, 0.6, 0.2),
  // h.v = 0.316228, F = 0.04 + 0.96 (1 - h.v)^5 = 0.183491; red = (1 - F) 0.8 / pi = 0.207922.
  const GgxTerms t = ggx({{0.8f, 0.3f, 0.2f}, 0.0f, 0.5f}, {0, 0, 1}, {0, 0.6f, -0.8f}, {0, 0, 1}, glm::vec3(1.0f));
  EXPECT_EQ(t.specular, glm::vec3(0.0f));
  EXPECT_NEAR(t.radiance.r, 0.2079220f, 2e-6f);
  EXPECT_NEAR(t.radiance.g, 0.0779707f, 2e-6f);
  EXPECT_NEAR(t.radiance.b, 0.0519805f, 2e-6f);
}

TEST(Ggx, RoughnessZeroStaysFinite) {
  // Raised to kGgxMinRoughness: head on, D = 1 / (pi alpha^2) with alpha = 0.045^2.
  const GgxTerms t = ggx({{0.8f, 0.3f, 0.2f}, 0.0f, 0.0f}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}, glm::vec3(1.0f));
  const float a = 0.045f * 0.045f;
  EXPECT_NEAR(t.d / (1.0f / (kPi * a * a)), 1.0f, 1e-4f);
  EXPECT_TRUE(std::isfinite(t.radiance.r));
}

}  // namespace
}  // namespace glint
