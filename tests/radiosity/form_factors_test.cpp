// Form factors against the closed forms of /work/shared/reference/form-factors.md (and the
// classic on-axis formulas): Lambert's exact point-to-polygon formula integrated over surface 1,
// and the ray-traced estimator (Wallace et al. 1989) with Embree visibility.
#include "radiosity/form_factors.h"

#include "radiosity/radiosity_scenes.h"

#include "accel/accel_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <vector>

namespace glint {
namespace {

using radiosity::pointToPolygonFormFactor;
using testing::polygonObject;
using testing::quadObject;
using testing::regularPolygon;
using testing::surfaceFormFactor;
using testing::coaxialDiscs;
using testing::cornerRectangle;
using testing::discPair;
using testing::Pair;
using testing::parallelPair;
using testing::parallelRectangles;
using testing::perpendicularPair;
using testing::perpendicularRectangles;

constexpr double kPi = std::numbers::pi;

// (1/A) ∫ F(p → polygon) dA over the parallelogram p0 + s e1 + t e2 (normal along e1 × e2), by
// the midpoint rule on an n × n grid.
double integrateOverRectangle(glm::dvec3 p0, glm::dvec3 e1, glm::dvec3 e2, const std::vector<glm::dvec3>& polygon, int n) {
  const glm::dvec3 normal = glm::normalize(glm::cross(e1, e2));
  double sum = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      sum += pointToPolygonFormFactor(p0 + (i + 0.5) / n * e1 + (j + 0.5) / n * e2, normal, polygon);
  return sum / double(n * n);
}

TEST(FormFactorExact, ClosedFormsForTheReference) {
  // The closed forms as typed here reproduce form-factors.md's check values.
  EXPECT_NEAR(coaxialDiscs(1, 0.5, 1), 0.117218, 1e-6);
  EXPECT_NEAR(parallelRectangles(1, 1, 1), 0.199825, 1e-6);
  EXPECT_NEAR(parallelRectangles(2, 1, 0.5), 0.508989, 1e-6);
  EXPECT_NEAR(perpendicularRectangles(1, 1, 1), 0.200044, 1e-6);
  EXPECT_NEAR(perpendicularRectangles(2, 1, 0.5), 0.166855, 1e-6);
  EXPECT_NEAR(perpendicularRectangles(1, 2, 0.5), 0.078650, 1e-6);
}

TEST(FormFactorExact, PointOnTheAxisOfASquare) {
  for (double c : {0.25, 1.0, 3.0}) {
    // A 2 × 2 square centred above the point: four corner rectangles of 1 × 1.
    const std::vector<glm::dvec3> square{{-1, -1, c}, {1, -1, c}, {1, 1, c}, {-1, 1, c}};
    EXPECT_NEAR(pointToPolygonFormFactor({0, 0, 0}, {0, 0, 1}, square), 4 * cornerRectangle(1, 1, c), 1e-12) << c;
    // Off the axis, under a corner of a 1 × 2 rectangle; the orientation of the polygon does not matter.
    const std::vector<glm::dvec3> rect{{0, 0, c}, {0, 2, c}, {1, 2, c}, {1, 0, c}};
    EXPECT_NEAR(pointToPolygonFormFactor({0, 0, 0}, {0, 0, 1}, rect), cornerRectangle(1, 2, c), 1e-12) << c;
  }
  // A polygon covering nearly the whole hemisphere: F -> 1.
  const std::vector<glm::dvec3> big{{-100, -100, 1}, {100, -100, 1}, {100, 100, 1}, {-100, 100, 1}};
  EXPECT_NEAR(pointToPolygonFormFactor({0, 0, 0}, {0, 0, 1}, big), 1.0, 1e-3);
}

TEST(FormFactorExact, PointOnTheAxisOfADisc) {
  // A disc of radius r at height h on the axis: F = r² / (h² + r²). The inscribed 64-gon lies between
  // the discs of its inradius and circumradius, and its area ratio bounds how far it is from the disc.
  const int k = 64;
  for (double h : {0.2, 1.0, 4.0}) {
    const double r = 1.0, inradius = r * std::cos(kPi / k);
    const double polygon = pointToPolygonFormFactor({0, 0, 0}, {0, 0, 1}, regularPolygon({0, 0, h}, r, k));
    const double disc = r * r / (h * h + r * r), inner = inradius * inradius / (h * h + inradius * inradius);
    EXPECT_LT(polygon, disc) << h;
    EXPECT_GT(polygon, inner) << h;
    const double areaRatio = k * std::sin(2 * kPi / k) / (2 * kPi);  // 64-gon area / disc area
    EXPECT_NEAR(polygon / disc, 1.0, 1.0 - areaRatio) << h;
  }
}

TEST(FormFactorExact, ParallelCoaxialDiscs) {
  // Surface 1 is the exact disc r1 = 1 (a polar midpoint grid), surface 2 the 64-gon of r2 = 0.5.
  const std::vector<glm::dvec3> disc2 = regularPolygon({0, 0, 1}, 0.5, 64);
  const int nr = 200, nphi = 200;
  double sum = 0.0, area = 0.0;
  for (int i = 0; i < nr; ++i)
    for (int j = 0; j < nphi; ++j) {
      const double r = (i + 0.5) / nr, phi = 2 * kPi * (j + 0.5) / nphi, w = r;
      sum += w * pointToPolygonFormFactor({r * std::cos(phi), r * std::sin(phi), 0}, {0, 0, 1}, disc2);
      area += w;
    }
  const double f = sum / area;
  std::printf("discs: %.6f (closed form 0.117218)\n", f);
  // The 64-gon has 0.16% less area than the disc: the same fraction of F, ~2e-4.
  EXPECT_NEAR(f, 0.117218, 3e-4);
  EXPECT_LT(f, 0.117218);
}

TEST(FormFactorExact, ParallelRectangles) {
  const double unit = integrateOverRectangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}, 200);
  const double wide =
      integrateOverRectangle({0, 0, 0}, {2, 0, 0}, {0, 1, 0}, {{0, 0, 0.5}, {2, 0, 0.5}, {2, 1, 0.5}, {0, 1, 0.5}}, 200);
  std::printf("parallel: %.6f (0.199825), %.6f (0.508989)\n", unit, wide);
  EXPECT_NEAR(unit, 0.199825, 1e-4);
  EXPECT_NEAR(wide, 0.508989, 1e-4);
}

TEST(FormFactorExact, PerpendicularRectanglesSharingAnEdge) {
  // Surface 1 in z = 0 (x along the edge, width along y, facing +z); surface 2 in y = 0 (width along z).
  const auto f = [](double l, double w1, double w2) {
    return integrateOverRectangle({0, 0, 0}, {l, 0, 0}, {0, w1, 0}, {{0, 0, 0}, {l, 0, 0}, {l, 0, w2}, {0, 0, w2}}, 300);
  };
  const double a = f(1, 1, 1), b = f(2, 1, 0.5), c = f(1, 2, 0.5);
  std::printf("perpendicular: %.6f (0.200044), %.6f (0.166855), %.6f (0.078650)\n", a, b, c);
  EXPECT_NEAR(a, 0.200044, 1e-3);
  EXPECT_NEAR(b, 0.166855, 1e-3);
  EXPECT_NEAR(c, 0.078650, 1e-3);
}

// ---- The ray-traced estimator, through meshing and Embree ----

double rayEstimate(const Pair& pair, double patchSize, radiosity::FormFactorOptions options) {
  const accel::AccelScene accel(pair.scene);
  const radiosity::PatchMesh patches = radiosity::meshPatches(accel, patchSize);
  return surfaceFormFactor(accel, patches.elements, 0, 1, options);
}

using radiosity::PointRule;

const char* ruleName(PointRule rule) { return rule == PointRule::RayCast ? "ray cast" : "Lambert x visibility"; }

TEST(FormFactorRay, ClosedFormConfigurations) {
  const struct {
    Pair pair;
    double patchSize;
    const char* name;
  } cases[] = {{parallelPair(1, 1, 1), 0.5, "unit squares at 1"},
               {parallelPair(2, 1, 0.5), 0.5, "2x1 at 0.5"},
               {perpendicularPair(1, 1, 1), 0.5, "perpendicular 1,1,1"},
               {perpendicularPair(2, 1, 0.5), 0.5, "perpendicular 2,1,0.5"},
               {discPair(), 2.0, "discs 1, 0.5 at 1"}};
  for (PointRule rule : {PointRule::RayCast, PointRule::LambertTimesVisibility})
    for (const auto& c : cases) {
      const double f = rayEstimate(c.pair, c.patchSize, {16, 16, rule});
      std::printf("%s, %s: %.6f vs %.6f (%+.2f%%)\n", ruleName(rule), c.name, f, c.pair.exact, 100 * (f / c.pair.exact - 1));
      EXPECT_NEAR(f / c.pair.exact, 1.0, 0.03) << c.name;
    }
}

TEST(FormFactorRay, ErrorShrinksWithSamples) {
  // Each surface one quad of two elements. The ray-cast rule's variance is unbounded where two
  // elements meet at an edge, so it is held to this on the parallel pair only.
  const struct {
    Pair pair;
    PointRule rule;
  } cases[] = {{parallelPair(1, 1, 1), PointRule::RayCast},
               {parallelPair(1, 1, 1), PointRule::LambertTimesVisibility},
               {perpendicularPair(1, 1, 1), PointRule::LambertTimesVisibility}};
  for (const auto& c : cases) {
    // Receivers on a 2 x 2, 8 x 8, 32 x 32 grid; 4, 64, 256 points on the source per receiver.
    std::vector<double> errors;
    for (const auto& [receivers, sources] : {std::pair{4, 4}, std::pair{64, 64}, std::pair{1024, 256}}) {
      errors.push_back(std::fabs(rayEstimate(c.pair, 2.0, {receivers, sources, c.rule}) / c.pair.exact - 1));
      std::printf("%s, %d x %d samples: relative error %.5f\n", ruleName(c.rule), receivers, sources, errors.back());
    }
    EXPECT_LT(errors[2], errors[0] / 4);
    EXPECT_LT(errors[2], 0.003);
  }
}

TEST(FormFactorRay, Reciprocity) {
  const Pair pair = perpendicularPair(2, 1, 0.5);
  const accel::AccelScene accel(pair.scene);
  const radiosity::PatchMesh patches = radiosity::meshPatches(accel, 2.5);
  const radiosity::FormFactorOptions options{256, 64, PointRule::LambertTimesVisibility, false};
  const double f12 = surfaceFormFactor(accel, patches.elements, 0, 1, options);
  const double f21 = surfaceFormFactor(accel, patches.elements, 1, 0, options);
  // A_1 F_12 = A_2 F_21 with A_1 = 2, A_2 = 1: two independent estimates of one exchange.
  std::printf("reciprocity: A1 F12 = %.6f, A2 F21 = %.6f, exact %.6f\n", 2 * f12, 1 * f21, 2 * pair.exact);
  EXPECT_NEAR(2 * f12 / f21, 1.0, 0.01);
  EXPECT_NEAR(f21 / (2 * pair.exact), 1.0, 0.01);
}

TEST(FormFactorRay, Blockers) {
  for (PointRule rule : {PointRule::RayCast, PointRule::LambertTimesVisibility}) {
    const radiosity::FormFactorOptions options{32, 32, rule};
    // A plane between the squares hides them from each other entirely.
    Pair full = parallelPair(1, 1, 1);
    full.scene.objects.push_back(quadObject({-5, -5, 0.5f}, {10, 0, 0}, {0, 10, 0}));
    EXPECT_EQ(rayEstimate(full, 2.0, options), 0.0);
    // A half-plane x < 0.5 at the middle height blocks a segment when its midpoint has x < 0.5: by
    // the symmetry x -> 1 - x, exactly half of the exchange.
    Pair half = parallelPair(1, 1, 1);
    half.scene.objects.push_back(quadObject({-10, -10, 0.5f}, {10.5f, 0, 0}, {0, 20, 0}));
    const double f = rayEstimate(half, 2.0, options);
    std::printf("%s, half blocked: %.6f vs %.6f\n", ruleName(rule), f, 0.5 * half.exact);
    EXPECT_NEAR(f / (0.5 * half.exact), 1.0, 0.03);
    // A blocker behind a surface changes nothing.
    Pair behind = parallelPair(1, 1, 1);
    behind.scene.objects.push_back(quadObject({-5, -5, -0.5f}, {10, 0, 0}, {0, 10, 0}));
    EXPECT_EQ(rayEstimate(behind, 2.0, options), rayEstimate(parallelPair(1, 1, 1), 2.0, options));
  }
}

TEST(FormFactorRay, PointEstimateAgainstLambert) {
  // From one point to a square element, no blockers: the estimate converges to the exact value.
  Scene empty;
  const accel::AccelScene accel(empty);
  const radiosity::Element square = radiosity::makeElement({{-1, -1, 1}, {-1, 1, 1}, {1, 1, 1}, {1, -1, 1}});
  ASSERT_NEAR(square.area, 4.0, 1e-12);
  ASSERT_NEAR(square.normal.z, -1.0f, 0.0f);
  const double exact = 4 * cornerRectangle(1, 1, 1);
  const double f = radiosity::pointToElementFormFactor(accel, {0, 0, 0}, {0, 0, 1}, square, 4096, 7);
  std::printf("point to square: %.6f vs %.6f\n", f, exact);
  EXPECT_NEAR(f / exact, 1.0, 0.01);
  // The Lambert rule is exact for a fully visible element, at any sample count.
  EXPECT_NEAR(radiosity::pointToElementFormFactor(accel, {0, 0, 0}, {0, 0, 1}, square, 1, 7, PointRule::LambertTimesVisibility),
              exact, 1e-6);
  // Half of the element behind the point's plane: the Lambert rule clips it away.
  const radiosity::Element tilted = radiosity::makeElement({{-1, -1, 1.5f}, {-1, 1, 1.5f}, {1, 1, -0.5f}, {1, -1, -0.5f}});
  const double front = pointToPolygonFormFactor({0, 0, 0}, {0, 0, 1}, {{-1, -1, 1.5}, {-1, 1, 1.5}, {0.5, 1, 0}, {0.5, -1, 0}});
  EXPECT_NEAR(radiosity::pointToElementFormFactor(accel, {0, 0, 0}, {0, 0, 1}, tilted, 64, 7, PointRule::LambertTimesVisibility),
              front, 1e-6);
  EXPECT_NEAR(radiosity::pointToElementFormFactor(accel, {0, 0, 0}, {0, 0, 1}, tilted, 16384, 7) / front, 1.0, 0.02);
  // Deterministic for a seed.
  EXPECT_EQ(f, radiosity::pointToElementFormFactor(accel, {0, 0, 0}, {0, 0, 1}, square, 4096, 7));
  // A square behind the point's surface, or facing away, exchanges nothing.
  EXPECT_EQ(radiosity::pointToElementFormFactor(accel, {0, 0, 2}, {0, 0, 1}, square, 64, 7), 0.0);
  EXPECT_EQ(radiosity::pointToElementFormFactor(accel, {0, 0, 0}, {0, 0, -1}, square, 64, 7), 0.0);
}

}  // namespace
}  // namespace glint
