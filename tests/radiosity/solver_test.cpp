// The inside of a closed box: rows of F sum to 1, and with uniform ρ and E both solvers give
// B = E / (1 − ρ) (form-factors.md, Enclosures), independently of the thread count.
#include "radiosity/solver.h"

#include "radiosity/radiosity_scenes.h"

#include <glint/shapes.h>

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <cstdio>
#include <numbers>

namespace glint {
namespace {

using testing::boxMaterial;
using testing::insideOfABox;
using testing::quadObject;
using testing::stopAt;

struct Box {
  Scene scene = insideOfABox(boxMaterial());
  accel::AccelScene accel{scene};
  radiosity::PatchMesh patches = radiosity::meshPatches(accel, 0.5);
  // With the default options (reciprocal), computed once for the tests that share it.
  radiosity::FormFactorMatrix f = radiosity::computeFormFactors(accel, patches.elements, {}, 0);
};

const Box& sharedBox() {
  static const Box box;
  return box;
}

TEST(RadiosityBox, RowsOfTheEnclosureSumToOne) {
  const Box& box = sharedBox();
  ASSERT_EQ(box.patches.elements.size(), 6u * 2u * 9u);  // √2 / 0.5 -> 3² per triangle
  // Raw estimates (not made reciprocal): their reciprocity is a check of its own.
  radiosity::FormFactorOptions options;
  options.reciprocal = false;
  const radiosity::FormFactorMatrix f = radiosity::computeFormFactors(box.accel, box.patches.elements, options, 0);
  double worst = 0.0, mean = 0.0, asymmetry = 0.0, exchange = 0.0;
  const auto& e = box.patches.elements;
  for (std::size_t i = 0; i < f.size; ++i) {
    double row = 0.0;
    for (std::size_t j = 0; j < f.size; ++j) {
      row += f(i, j);
      EXPECT_GE(f(i, j), 0.0);
      if (e[i].object == e[j].object) {
        EXPECT_EQ(f(i, j), 0.0);  // coplanar
      }
      asymmetry += std::fabs(e[i].area * f(i, j) - e[j].area * f(j, i));
      exchange += e[i].area * f(i, j);
    }
    worst = std::max(worst, std::fabs(row - 1));
    mean += row / double(f.size);
  }
  const double reciprocity = asymmetry / exchange;  // Σ |A_i F_ij - A_j F_ji| / Σ A_i F_ij
  std::printf("box rows: mean %.5f, worst |sum - 1| %.5f; reciprocity error %.4f\n", mean, worst, reciprocity);
  EXPECT_LT(worst, 0.02);
  EXPECT_NEAR(mean, 1.0, 0.005);
  EXPECT_LT(reciprocity, 0.02);
  // Made reciprocal, the rows still sum to 1.
  const radiosity::FormFactorMatrix& g = box.f;
  double worstReciprocal = 0.0;
  for (std::size_t i = 0; i < g.size; ++i) {
    double row = 0.0;
    for (std::size_t j = 0; j < g.size; ++j) row += g(i, j);
    worstReciprocal = std::max(worstReciprocal, std::fabs(row - 1));
  }
  std::printf("box rows, reciprocal matrix: worst |sum - 1| %.5f\n", worstReciprocal);
  EXPECT_LT(worstReciprocal, 0.02);
}

TEST(RadiosityBox, BothSolversGiveEOverOneMinusRho) {
  const Box& box = sharedBox();
  const radiosity::FormFactorMatrix& f = box.f;
  const radiosity::SolverOptions options = stopAt(1e-6, 10000);
  const radiosity::Solution gs = radiosity::solveGaussSeidel(box.patches.elements, f, options);
  const radiosity::Solution pr = radiosity::solveProgressive(box.patches.elements, f, options);
  ASSERT_TRUE(gs.converged);
  ASSERT_TRUE(pr.converged);
  EXPECT_LT(gs.remainingFraction, 1e-6);
  EXPECT_LT(pr.remainingFraction, 1e-6);
  const Material m = boxMaterial();
  const glm::dvec3 rho(glm::vec3(m.diffuse)), e = std::numbers::pi * glm::dvec3(glm::vec3(m.emission));
  const glm::dvec3 exact = e / (1.0 - rho);
  double worstGs = 0.0, worstPr = 0.0, worstApart = 0.0;
  for (std::size_t i = 0; i < f.size; ++i)
    for (int c = 0; c < 3; ++c) {
      worstGs = std::max(worstGs, std::fabs(gs.radiosity[i][c] / exact[c] - 1));
      worstPr = std::max(worstPr, std::fabs(pr.radiosity[i][c] / exact[c] - 1));
      worstApart = std::max(worstApart, std::fabs(pr.radiosity[i][c] / gs.radiosity[i][c] - 1));
    }
  std::printf("box B: Gauss-Seidel %d sweeps, worst error %.5f; progressive %d shots, worst error %.5f; apart %.2e\n",
              gs.iterations, worstGs, pr.iterations, worstPr, worstApart);
  EXPECT_LT(worstGs, 0.02);
  EXPECT_LT(worstPr, 0.02);
  // The same system solved twice: they differ by what each leaves undistributed (tolerance 1e-6,
  // amplified at most by 1 / (1 - ρ)).
  EXPECT_LT(worstApart, 1e-4);

  // A looser tolerance stops earlier, with the unshot fraction it reports under it.
  const radiosity::Solution loose = radiosity::solveProgressive(box.patches.elements, f, stopAt(1e-2, 10000));
  EXPECT_TRUE(loose.converged);
  EXPECT_LT(loose.remainingFraction, 1e-2);
  EXPECT_LT(loose.iterations, pr.iterations);
  // Too few shots: not converged, and it says so.
  const radiosity::Solution cut = radiosity::solveProgressive(box.patches.elements, f, stopAt(1e-6, 3));
  EXPECT_FALSE(cut.converged);
  EXPECT_EQ(cut.iterations, 3);
  EXPECT_GT(cut.remainingFraction, 1e-6);
}

TEST(RadiosityBox, OnlyTheLampEmits) {
  // One emitting face: energy balance. Every element's B is at least its E; the power leaving all
  // surfaces is the emitted power times 1 / (1 − ρ) in a closed box of uniform ρ (each bounce keeps ρ).
  // The box's form factors (geometry only), its first face's elements the only ones emitting.
  const Box& box = sharedBox();
  const radiosity::FormFactorMatrix& f = box.f;
  radiosity::PatchMesh patches = box.patches;
  for (radiosity::Element& e : patches.elements)
    if (e.object != 0) e.emission = glm::dvec3(0.0);
  const radiosity::Solution gs = radiosity::solveGaussSeidel(patches.elements, f, stopAt(1e-7, 10000));
  const radiosity::Solution pr = radiosity::solveProgressive(patches.elements, f, stopAt(1e-7, 100000));
  ASSERT_TRUE(gs.converged);
  ASSERT_TRUE(pr.converged);
  glm::dvec3 emitted(0.0), leaving(0.0);
  for (std::size_t i = 0; i < f.size; ++i) {
    emitted += patches.elements[i].area * patches.elements[i].exitance();
    leaving += patches.elements[i].area * gs.radiosity[i];
    for (int c = 0; c < 3; ++c) {
      EXPECT_GE(gs.radiosity[i][c], patches.elements[i].exitance()[c]);
      EXPECT_NEAR(pr.radiosity[i][c] / gs.radiosity[i][c], 1.0, 1e-4);
    }
  }
  const glm::dvec3 rho(glm::vec3(boxMaterial().diffuse));
  for (int c = 0; c < 3; ++c) {
    std::printf("channel %d: power out / (emitted / (1 - rho)) = %.5f\n", c, leaving[c] / (emitted[c] / (1 - rho[c])));
    EXPECT_NEAR(leaving[c] / (emitted[c] / (1 - rho[c])), 1.0, 0.02);
  }
}

TEST(RadiosityBox, AnExactSphereInside) {
  // A sphere in the box: its elements lie on its tessellation, inside the exact sphere Embree
  // intersects, yet each sees the whole box (its rows sum to 1), and the box's rows, now partly
  // shadowed by the sphere, still sum to 1 with the sphere's elements.
  Scene s = insideOfABox(boxMaterial());
  Object ball;
  Sphere sphere;
  sphere.radius = 0.25f;
  sphere.subdivisions = 3;
  ball.sphere = sphere;
  ball.mesh = std::make_shared<Mesh>(tessellate(sphere));
  ball.worldFromObject = glm::translate(glm::mat4(1.0f), {0.5f, 0.5f, 0.5f});
  s.objects.push_back(ball);
  const accel::AccelScene accel(s);
  ASSERT_TRUE(accel.shapes().back().isSphere);
  const radiosity::PatchMesh patches = radiosity::meshPatches(accel, 1.0);
  // Raw estimates. A sphere element's row is Lambert's exact value over the box at each point,
  // plus the ~0.5% by which the tessellation sees itself (recursive subdivision is not quite
  // convex), less what the jittered points' visibility rays lose.
  const radiosity::FormFactorMatrix f =
      radiosity::computeFormFactors(accel, patches.elements, {16, 16, radiosity::PointRule::LambertTimesVisibility, false}, 0);
  double worstSphere = 0.0, worstBox = 0.0, toSphere = 0.0, boxArea = 0.0;
  for (std::size_t i = 0; i < f.size; ++i) {
    double row = 0.0, rowToSphere = 0.0;
    for (std::size_t j = 0; j < f.size; ++j) {
      row += f(i, j);
      if (patches.elements[j].object == 6) rowToSphere += f(i, j);
    }
    if (patches.elements[i].object == 6) {
      worstSphere = std::max(worstSphere, std::fabs(row - 1));
    } else {
      worstBox = std::max(worstBox, std::fabs(row - 1));
      toSphere += patches.elements[i].area * rowToSphere;
      boxArea += patches.elements[i].area;
    }
  }
  // Reciprocity: the box sends the sphere A_sphere / A_box of its energy (the sphere's rows sum to 1).
  double sphereArea = 0.0;
  for (const radiosity::Element& e : patches.elements)
    if (e.object == 6) sphereArea += e.area;
  std::printf("sphere in the box: worst row error sphere %.5f, box %.5f; box to sphere %.5f vs %.5f\n", worstSphere,
              worstBox, toSphere / boxArea, sphereArea / boxArea);
  EXPECT_LT(worstSphere, 0.02);
  EXPECT_LT(worstBox, 0.04);  // 4 x 4 receiver points here: the box alone is held to 2% above
  EXPECT_NEAR(toSphere / sphereArea, 1.0, 0.02);
}

TEST(RadiosityBox, FormFactorsDoNotDependOnTheThreadCount) {
  const Box& box = sharedBox();
  const radiosity::FormFactorMatrix one = radiosity::computeFormFactors(box.accel, box.patches.elements, {4, 4, radiosity::PointRule::RayCast}, 1);
  const radiosity::FormFactorMatrix two = radiosity::computeFormFactors(box.accel, box.patches.elements, {4, 4, radiosity::PointRule::RayCast}, 2);
  const radiosity::FormFactorMatrix three = radiosity::computeFormFactors(box.accel, box.patches.elements, {4, 4, radiosity::PointRule::RayCast}, 3);
  EXPECT_EQ(one.values, two.values);
  EXPECT_EQ(one.values, three.values);
  const radiosity::Solution a = radiosity::solveProgressive(box.patches.elements, one, stopAt(1e-5, 10000));
  const radiosity::Solution b = radiosity::solveProgressive(box.patches.elements, two, stopAt(1e-5, 10000));
  EXPECT_EQ(a.radiosity, b.radiosity);
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST(RadiosityBox, NothingEmitsNothingLeaves) {
  Material dark = boxMaterial();
  dark.emission = {0, 0, 0, 1};
  const Scene s = insideOfABox(dark);
  const accel::AccelScene accel(s);
  const radiosity::PatchMesh patches = radiosity::meshPatches(accel, 2.0);
  const radiosity::FormFactorMatrix f = radiosity::computeFormFactors(accel, patches.elements, {2, 2}, 1);
  for (const auto& solution : {radiosity::solveGaussSeidel(patches.elements, f, {}), radiosity::solveProgressive(patches.elements, f, {})}) {
    EXPECT_TRUE(solution.converged);
    for (const glm::dvec3& b : solution.radiosity) EXPECT_EQ(b, glm::dvec3(0.0));
  }
}

}  // namespace
}  // namespace glint
