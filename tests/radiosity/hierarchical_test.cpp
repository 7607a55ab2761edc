// Hierarchical radiosity against independent truth: the closed box's B = E / (1 − ρ), the dense
// matrix solved by Gauss-Seidel, refinement that follows the light, and thread-count invariance.
#include "radiosity/hierarchical.h"

#include "radiosity/radiosity_scenes.h"
#include "radiosity/solver.h"

#include <glint/error.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <numbers>
#include <set>
#include <tuple>

namespace glint {
namespace {

using testing::boxMaterial;
using testing::insideOfABox;
using testing::quadObject;
using testing::stopAt;

// The closed box with only its first face emitting.
Scene boxWithALamp() {
  Scene s = insideOfABox(boxMaterial());
  for (std::size_t o = 1; o < s.objects.size(); ++o) s.objects[o].material.emission = {0.0f, 0.0f, 0.0f, 1.0f};
  return s;
}

double totalArea(const radiosity::PatchMesh& m) {
  double a = 0.0;
  for (const radiosity::Element& e : m.elements) a += e.area;
  return a;
}

TEST(HierarchicalRadiosity, ClosedBoxGivesEOverOneMinusRho) {
  const Scene scene = insideOfABox(boxMaterial());
  const accel::AccelScene accel(scene);
  const radiosity::PatchMesh patches = radiosity::meshPatches(accel, 0.5);
  radiosity::HierarchicalOptions options;
  // Errors add up over a leaf's links at all levels (measured: epsilon 1e-3, depth 2: 6%;
  // 3e-4, depth 1: 0.37%), so the box asks for a fine epsilon, which refines nearly every link.
  options.epsilon = 3e-4;
  options.maxDepth = 1;
  options.tolerance = 1e-6;
  const radiosity::HierarchicalSolution s = radiosity::solveHierarchical(accel, patches, options);
  ASSERT_TRUE(s.converged);
  EXPECT_LT(s.remainingFraction, 1e-6);
  EXPECT_GT(s.leaves.elements.size(), patches.elements.size());  // it did refine
  EXPECT_NEAR(totalArea(s.leaves), totalArea(patches), 1e-9 * totalArea(patches));
  const Material m = boxMaterial();
  const glm::dvec3 rho(glm::vec3(m.diffuse)), e = std::numbers::pi * glm::dvec3(glm::vec3(m.emission));
  const glm::dvec3 exact = e / (1.0 - rho);
  double worst = 0.0;
  for (std::size_t i = 0; i < s.radiosity.size(); ++i) {
    const glm::dvec3 b = s.radiosity[i];
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(b[c] / exact[c] - 1.0));
  }
  std::printf("closed box: %zu roots, %zu leaves, %zu links, %d iterations; worst |B / (E / (1 - rho)) - 1| %.5f\n",
              patches.elements.size(), s.leaves.elements.size(), s.links, s.iterations, worst);
  EXPECT_LT(worst, 0.01);
}

// The area-weighted mean of the leaves' B over each root patch. Leaves come root by root, in
// order, so each root's leaves are those whose area adds up to its own.
std::vector<glm::dvec3> perRoot(const radiosity::PatchMesh& patches, const radiosity::HierarchicalSolution& s) {
  std::vector<glm::dvec3> out(patches.elements.size(), glm::dvec3(0.0));
  std::size_t leaf = 0;
  for (std::size_t i = 0; i < patches.elements.size(); ++i) {
    double area = 0.0;
    while (leaf < s.leaves.elements.size() && area < patches.elements[i].area * (1.0 - 1e-9)) {
      out[i] += s.leaves.elements[leaf].area * s.radiosity[leaf];
      area += s.leaves.elements[leaf].area;
      ++leaf;
    }
    out[i] /= area;
  }
  EXPECT_EQ(leaf, s.leaves.elements.size());
  return out;
}

TEST(HierarchicalRadiosity, AgreesWithTheDenseSolverPerPatch) {
  // Measured: worst 3.4%, mean 0.53% over patches and channels (epsilon 2e-4, depth 2; 5e-5:
  // worst 2.0%); the dense matrix itself carries ~1-2% of sampling noise (RadiosityBox's row sums).
  const Scene scene = boxWithALamp();
  const accel::AccelScene accel(scene);
  const radiosity::PatchMesh patches = radiosity::meshPatches(accel, 0.5);
  const radiosity::FormFactorMatrix f = radiosity::computeFormFactors(accel, patches.elements, {}, 0);
  const radiosity::Solution dense = radiosity::solveGaussSeidel(patches.elements, f, stopAt(1e-7, 10000));
  ASSERT_TRUE(dense.converged);
  radiosity::HierarchicalOptions options;
  options.epsilon = 2e-4;
  options.maxDepth = 2;
  options.tolerance = 1e-7;
  const radiosity::HierarchicalSolution s = radiosity::solveHierarchical(accel, patches, options);
  ASSERT_TRUE(s.converged);
  const std::vector<glm::dvec3> b = perRoot(patches, s);
  double worst = 0.0, mean = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double err = std::fabs(b[i][c] / dense.radiosity[i][c] - 1.0);
      worst = std::max(worst, err);
      mean += err / double(3 * b.size());
    }
  std::printf("box with a lamp: %zu roots, %zu leaves, %zu links (dense: %zu entries); per patch against Gauss-Seidel: "
              "worst %.4f, mean %.4f\n",
              patches.elements.size(), s.leaves.elements.size(), s.links, f.values.size(), worst, mean);
  EXPECT_LT(worst, 0.04);
  EXPECT_LT(mean, 0.01);
}

TEST(HierarchicalRadiosity, TheSameBytesForAnyThreadCount) {
  const Scene scene = boxWithALamp();
  const accel::AccelScene accel(scene);
  const radiosity::PatchMesh patches = radiosity::meshPatches(accel, 0.5);
  radiosity::HierarchicalOptions options;
  options.epsilon = 1e-3;
  options.maxDepth = 2;
  options.threads = 1;
  const radiosity::HierarchicalSolution one = radiosity::solveHierarchical(accel, patches, options);
  for (int threads : {2, 3}) {
    options.threads = threads;
    const radiosity::HierarchicalSolution s = radiosity::solveHierarchical(accel, patches, options);
    EXPECT_EQ(s.links, one.links);
    EXPECT_EQ(s.elements, one.elements);
    EXPECT_EQ(s.iterations, one.iterations);
    ASSERT_EQ(s.radiosity.size(), one.radiosity.size());
    ASSERT_EQ(s.leaves.positions.size(), one.leaves.positions.size());
    EXPECT_EQ(std::memcmp(s.radiosity.data(), one.radiosity.data(), s.radiosity.size() * sizeof(glm::dvec3)), 0);
    EXPECT_EQ(std::memcmp(s.leaves.positions.data(), one.leaves.positions.data(),
                          s.leaves.positions.size() * sizeof(glm::vec3)),
              0);
    for (std::size_t i = 0; i < s.leaves.elements.size(); ++i)
      EXPECT_EQ(s.leaves.elements[i].vertexIndex, one.leaves.elements[i].vertexIndex);
  }
}

// A 4 x 4 floor and, 3.5 away, a wall, lit by a 0.25 x 0.25 lamp 0.3 above one corner of the floor.
Scene smallLampOverAFloor() {
  Material grey;
  grey.diffuse = {0.5f, 0.5f, 0.5f, 1.0f};
  grey.emission = {0.0f, 0.0f, 0.0f, 1.0f};
  Material lamp = grey;
  lamp.emission = {20.0f, 20.0f, 20.0f, 1.0f};
  Scene s;
  s.objects.push_back(quadObject({0.0f, 0.0f, 0.0f}, {4.0f, 0.0f, 0.0f}, {0.0f, 4.0f, 0.0f}, grey));         // up
  s.objects.push_back(quadObject({4.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 1.5f}, {0.0f, 4.0f, 0.0f}, grey));         // -x
  s.objects.push_back(quadObject({0.375f, 0.375f, 0.3f}, {0.0f, 0.25f, 0.0f}, {0.25f, 0.0f, 0.0f}, lamp));  // down
  return s;
}

TEST(HierarchicalRadiosity, RefinementFollowsTheLightAndLinksStayLinear) {
  const Scene scene = smallLampOverAFloor();
  const accel::AccelScene accel(scene);
  const radiosity::PatchMesh patches = radiosity::meshPatches(accel, 1.0);
  radiosity::HierarchicalOptions options;
  options.maxDepth = 6;
  struct Counts {
    std::size_t leaves = 0, links = 0, near = 0, far = 0;
    double nearArea = 0.0, farArea = 0.0;
  };
  std::vector<Counts> counts;
  for (double epsilon : {1e-2, 1e-3, 1e-4}) {
    options.epsilon = epsilon;
    const radiosity::HierarchicalSolution s = radiosity::solveHierarchical(accel, patches, options);
    EXPECT_TRUE(s.converged);
    Counts c;
    c.leaves = s.leaves.elements.size();
    c.links = s.links;
    for (const radiosity::Element& e : s.leaves.elements) {
      const double d = glm::distance(glm::dvec2(e.centroid.x, e.centroid.y), glm::dvec2(0.5, 0.5));
      if (e.object == 0 && d < 1.0) ++c.near, c.nearArea += e.area;
      if (e.object == 1 || (e.object == 0 && d > 3.0)) ++c.far, c.farArea += e.area;
    }
    std::printf("epsilon %.0e: %zu leaves, %zu links (%.2f per leaf); near the lamp %zu leaves (%.1f per unit area), "
                "far %zu (%.1f per unit area)\n",
                epsilon, c.leaves, c.links, double(c.links) / double(c.leaves), c.near, double(c.near) / c.nearArea,
                c.far, double(c.far) / c.farArea);
    counts.push_back(c);
  }
  for (std::size_t k = 1; k < counts.size(); ++k) {
    EXPECT_GT(counts[k].near, 2 * counts[k - 1].near);  // a smaller epsilon refines near the lamp
    EXPECT_GT(counts[k].leaves, counts[k - 1].leaves);
  }
  const Counts& finest = counts.back();
  // Far from the lamp the mesh stays coarse: leaves per area at least 10 times sparser than near it.
  EXPECT_GT(double(finest.near) / finest.nearArea, 10.0 * double(finest.far) / finest.farArea);
  // Links grow with leaves, not leaves²: a modest number per leaf at every epsilon (measured
  // 42, 27, 57 per leaf, the all-pairs links of the 124 roots being most of the coarsest), and the link
  // count grew by less than (leaf count ratio)² between the coarsest and finest.
  for (const Counts& c : counts) EXPECT_LT(c.links, 60 * c.leaves);
  const double leafRatio = double(finest.leaves) / double(counts.front().leaves);
  EXPECT_LT(double(finest.links) / double(counts.front().links), 2.0 * leafRatio);
}

TEST(HierarchicalRadiosity, MidpointsAreSharedAndLeavesTileTheirPatches) {
  const Scene scene = smallLampOverAFloor();
  const accel::AccelScene accel(scene);
  const radiosity::PatchMesh patches = radiosity::meshPatches(accel, 1.0);
  radiosity::HierarchicalOptions options;
  options.epsilon = 1e-4;
  const radiosity::HierarchicalSolution s = radiosity::solveHierarchical(accel, patches, options);
  ASSERT_GT(s.leaves.elements.size(), 4 * patches.elements.size());
  // The patches' vertices come first, unchanged.
  ASSERT_GE(s.leaves.positions.size(), patches.positions.size());
  for (std::size_t v = 0; v < patches.positions.size(); ++v) EXPECT_EQ(s.leaves.positions[v], patches.positions[v]);
  // Each leaf's indices name its own vertices, and no point is stored twice for one object.
  std::map<std::uint32_t, std::set<std::tuple<float, float, float>>> points;
  std::map<std::uint32_t, std::set<std::uint32_t>> indices;
  for (const radiosity::Element& e : s.leaves.elements)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t i = e.vertexIndex[std::size_t(k)];
      ASSERT_LT(i, s.leaves.positions.size());
      EXPECT_EQ(s.leaves.positions[i], e.vertices[std::size_t(k)]);
      indices[e.object].insert(i);
    }
  for (const auto& [object, set] : indices) {
    for (std::uint32_t i : set) {
      const glm::vec3 p = s.leaves.positions[i];
      EXPECT_TRUE(points[object].insert({p.x, p.y, p.z}).second) << "object " << object << " stores a point twice";
    }
  }
  // Per object, the leaves' area is the patches'.
  std::map<std::uint32_t, double> leafArea, patchArea;
  for (const radiosity::Element& e : s.leaves.elements) leafArea[e.object] += e.area;
  for (const radiosity::Element& e : patches.elements) patchArea[e.object] += e.area;
  for (const auto& [object, a] : patchArea) EXPECT_NEAR(leafArea[object], a, 1e-9 * a);
}

TEST(HierarchicalRadiosity, RejectsBadOptions) {
  const Scene scene = boxWithALamp();
  const accel::AccelScene accel(scene);
  const radiosity::PatchMesh patches = radiosity::meshPatches(accel, 1.0);
  radiosity::HierarchicalOptions options;
  options.maxDepth = 16;
  EXPECT_THROW(radiosity::solveHierarchical(accel, patches, options), Error);
  options = {};
  options.tolerance = 0.0;
  EXPECT_THROW(radiosity::solveHierarchical(accel, patches, options), Error);
}

}  // namespace
}  // namespace glint
