// Fresnel and Snell against closed forms (shared/reference/reflectance-models.md).
#include "shading/optics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace glint {
namespace {

TEST(Optics, FresnelAtNormalIncidence) {
  for (float n : {1.33f, 1.5f, 2.4f}) {
    const float f0 = ((n - 1.0f) / (n + 1.0f)) * ((n - 1.0f) / (n + 1.0f));
    EXPECT_NEAR(fresnelDielectric(1.0f, 1.0f / n), f0, 1e-7f) << n;  // entering
    EXPECT_NEAR(fresnelDielectric(1.0f, n), f0, 1e-7f) << n;         // leaving
  }
  EXPECT_NEAR(fresnelDielectric(1.0f, 1.0f / 1.5f), 0.04f, 1e-7f);
  EXPECT_NEAR(fresnelDielectric(0.3f, 1.0f), 0.0f, 1e-12f);  // no interface
}

TEST(Optics, FresnelAtBrewsterAndGrazing) {
  // At Brewster's angle tan(i) = n, r_p = 0, so F = r_s^2 / 2 with t = 90 deg - i.
  const double n = 1.5, i = std::atan(n), t = M_PI / 2 - i;
  const double rs = (std::cos(i) - n * std::cos(t)) / (std::cos(i) + n * std::cos(t));
  EXPECT_NEAR(fresnelDielectric(float(std::cos(i)), float(1.0 / n)), 0.5 * rs * rs, 1e-6);
  EXPECT_NEAR(fresnelDielectric(0.0f, 1.0f / 1.5f), 1.0f, 1e-6f);  // grazing: everything reflects
}

TEST(Optics, TotalInternalReflectionBeyondTheCriticalAngle) {
  const float n = 1.5f;
  const float critical = std::asin(1.0f / n);  // 41.81 degrees
  EXPECT_EQ(fresnelDielectric(std::cos(critical + 0.01f), n), 1.0f);
  EXPECT_LT(fresnelDielectric(std::cos(critical - 0.01f), n), 1.0f);
  const glm::vec3 n_(0, 0, 1);
  const float beyond = critical + 0.01f, below = critical - 0.01f;
  EXPECT_FALSE(refract(glm::vec3(std::sin(beyond), 0, -std::cos(beyond)), n_, n).has_value());
  EXPECT_TRUE(refract(glm::vec3(std::sin(below), 0, -std::cos(below)), n_, n).has_value());
}

TEST(Optics, SnellsLawAndMirror) {
  const float i = 0.6f, eta = 1.0f / 1.5f;
  const glm::vec3 d(std::sin(i), 0.0f, -std::cos(i));
  const auto t = refract(d, {0, 0, 1}, eta);
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(glm::length(*t), 1.0f, 1e-6f);
  EXPECT_NEAR(t->x, eta * std::sin(i), 1e-6f);  // sin t = eta sin i, in the plane of incidence
  EXPECT_NEAR(t->y, 0.0f, 1e-7f);
  EXPECT_LT(t->z, 0.0f);
  const glm::vec3 r = reflect(d, {0, 0, 1});
  EXPECT_NEAR(r.x, d.x, 1e-7f);
  EXPECT_NEAR(r.z, -d.z, 1e-7f);
}

TEST(Optics, AParallelSlabLeavesTheDirectionUnchanged) {
  // In through one face, out through the parallel one: the same direction (the displacement is
  // checked on a traced image in tests/trace).
  const float i = 0.9f, n = 1.5f;
  const glm::vec3 d(std::sin(i), 0.0f, -std::cos(i));
  const auto inside = refract(d, {0, 0, 1}, 1.0f / n);
  ASSERT_TRUE(inside);
  const auto out = refract(*inside, {0, 0, 1}, n);
  ASSERT_TRUE(out);
  EXPECT_NEAR(out->x, d.x, 1e-6f);
  EXPECT_NEAR(out->z, d.z, 1e-6f);
}

}  // namespace
}  // namespace glint
