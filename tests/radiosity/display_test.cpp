// The display mesh: radiance averaged to vertices, T-vertices fanned in, creases kept apart.
#include "radiosity/display.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>

namespace glint {
namespace {

using radiosity::Element;
using radiosity::PatchMesh;

Element element(const PatchMesh& m, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t object = 0) {
  Element e = radiosity::makeElement({m.positions[a], m.positions[b], m.positions[c]});
  e.vertexIndex = {a, b, c, 0u};
  e.object = object;
  return e;
}

// A coarse triangle C = (0,0) (2,0) (0,2) beside two fine ones across its hypotenuse, which meet
// at (1,1): a T-vertex on C's edge.
PatchMesh tVertexMesh() {
  PatchMesh m;
  m.positions = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {2, 2, 0}, {1, 1, 0}};
  m.elements.push_back(element(m, 0, 1, 2));
  m.elements.push_back(element(m, 1, 3, 4));
  m.elements.push_back(element(m, 4, 3, 2));
  return m;
}

TEST(RadiosityDisplay, TVerticesAreFannedIn) {
  const PatchMesh m = tVertexMesh();
  const std::vector<glm::dvec3> b = {glm::dvec3(std::numbers::pi), glm::dvec3(3 * std::numbers::pi), glm::dvec3(5 * std::numbers::pi)};
  const RadiositySolution s = radiosity::displaySolution(m, b);
  // C becomes a fan of 4 around its centroid (3 corners and the T-vertex); the fine ones stay.
  ASSERT_EQ(s.element.size(), 6u);
  EXPECT_EQ(std::count(s.element.begin(), s.element.end(), 0u), 4);
  // Every triangle of C keeps its winding (+z) and C's fan goes through the T-vertex (1, 1).
  bool throughT = false;
  double area = 0.0;
  for (std::size_t t = 0; t < s.element.size(); ++t) {
    const glm::vec3 p0 = s.positions[s.indices[3 * t]], p1 = s.positions[s.indices[3 * t + 1]], p2 = s.positions[s.indices[3 * t + 2]];
    const float z = glm::cross(p1 - p0, p2 - p0).z;
    EXPECT_GT(z, 0.0f) << t;
    area += 0.5 * double(z);
    for (int k = 0; k < 3; ++k) throughT |= s.element[t] == 0 && s.positions[s.indices[3 * t + std::size_t(k)]] == glm::vec3(1, 1, 0);
  }
  EXPECT_TRUE(throughT);
  EXPECT_NEAR(area, 4.0, 1e-6);  // the fan covers C exactly: no crack, no overlap
  // Radiance B/π averaged by area over the elements touching each vertex: (1,1) touches all three
  // (areas 2, 1, 1: (2·1 + 3 + 5) / 4 = 2.5); the corner (0,0) only C.
  const auto at = [&](glm::vec3 p) {
    for (std::size_t v = 0; v < s.positions.size(); ++v)
      if (s.positions[v] == p) return s.radiance[v].r;
    return -1.0f;
  };
  EXPECT_NEAR(at({1, 1, 0}), 2.5f, 1e-5f);
  EXPECT_NEAR(at({0, 0, 0}), 1.0f, 1e-6f);
  EXPECT_NEAR(at({2, 2, 0}), 4.0f, 1e-6f);
  // Along the shared edge both sides interpolate the same vertices: every display vertex at (1,1)
  // is one vertex.
  EXPECT_EQ(std::count(s.positions.begin(), s.positions.end(), glm::vec3(1, 1, 0)), 1);
}

// At a crease (a cube's edge) each face keeps its own radiance: a dark face below does not
// darken the edge of a bright one.
TEST(RadiosityDisplay, CreasesKeepTheirSidesApart) {
  PatchMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 1}, {1, 0, 1}};
  m.elements.push_back(element(m, 0, 1, 2));  // facing +z
  m.elements.push_back(element(m, 1, 0, 3));  // facing -y, sharing the edge 0-1
  m.elements.push_back(element(m, 1, 3, 4));
  const std::vector<glm::dvec3> b = {glm::dvec3(std::numbers::pi), glm::dvec3(0.0), glm::dvec3(0.0)};
  const RadiositySolution s = radiosity::displaySolution(m, b);
  // The +z triangle's corners all show its radiance 1.
  for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(s.radiance[s.indices[std::size_t(k)]].r, 1.0f);
  for (std::size_t k = 3; k < s.indices.size(); ++k) EXPECT_FLOAT_EQ(s.radiance[s.indices[k]].r, 0.0f);
}

}  // namespace
}  // namespace glint
