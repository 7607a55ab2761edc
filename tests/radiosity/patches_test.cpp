// Meshing into elements: n² sub-triangles per triangle, area kept, vertices shared, radiometry.
#include "radiosity/patches.h"

#include "radiosity/radiosity_scenes.h"

#include <glint/error.h>
#include <glint/shapes.h>

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <set>
#include <tuple>

namespace glint {
namespace {

using radiosity::meshPatches;
using testing::quadObject;

Object triangleObject(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  auto mesh = std::make_shared<Mesh>();
  mesh->positions = {a, b, c};
  mesh->indices = {0, 1, 2};
  Object o;
  o.mesh = mesh;
  return o;
}

double longestEdge(const radiosity::Element& e) {
  double l = 0.0;
  for (int k = 0; k < e.vertexCount; ++k)
    l = std::max(l, double(glm::distance(e.vertices[std::size_t(k)], e.vertices[std::size_t((k + 1) % e.vertexCount)])));
  return l;
}

TEST(RadiosityPatches, SplitsEachTriangleIntoNSquared) {
  Scene s;
  s.objects.push_back(triangleObject({0, 0, 0}, {1, 0, 0}, {0, 1, 0}));  // longest edge √2
  const accel::AccelScene accel(s);
  for (const auto& [size, n] : {std::pair{2.0, 1}, std::pair{1.5, 1}, std::pair{1.4, 2}, std::pair{0.5, 3}, std::pair{0.1, 15}}) {
    const radiosity::PatchMesh m = meshPatches(accel, size);
    ASSERT_EQ(m.elements.size(), std::size_t(n * n)) << size;
    EXPECT_EQ(m.positions.size(), std::size_t((n + 1) * (n + 2) / 2)) << size;  // the lattice, each point once
    double area = 0.0;
    for (const radiosity::Element& e : m.elements) {
      area += e.area;
      EXPECT_LE(longestEdge(e), size * (1 + 1e-6));
      EXPECT_NEAR(e.area, 0.5 / (n * n), 1e-7);  // a regular split: congruent pieces
      EXPECT_EQ(e.normal, glm::vec3(0, 0, 1));    // the parent's winding
      EXPECT_EQ(e.vertexCount, 3);
      for (int k = 0; k < 3; ++k) EXPECT_EQ(m.positions[e.vertexIndex[std::size_t(k)]], e.vertices[std::size_t(k)]);
    }
    EXPECT_NEAR(area, 0.5, 1e-7) << size;
  }
  EXPECT_THROW(meshPatches(accel, 0.0), Error);
  EXPECT_THROW(meshPatches(accel, -1.0), Error);
  EXPECT_THROW(meshPatches(accel, std::nan("")), Error);
}

TEST(RadiosityPatches, AreaIsPreservedOnATransformedMesh) {
  Scene s;
  s.objects.push_back(quadObject({0.3f, -1.2f, 2.0f}, {1.7f, 0.2f, 0.1f}, {-0.4f, 2.3f, 0.9f}));
  s.objects.back().worldFromObject = glm::rotate(glm::scale(glm::mat4(1.0f), {2.0f, 0.5f, 1.5f}), 0.7f, glm::vec3(1, 2, 3));
  const accel::AccelScene accel(s);
  const auto& world = accel.shapes()[0].mesh;
  double exact = 0.0;
  for (std::size_t t = 0; t < 6; t += 3) {
    const glm::dvec3 a(world.positions[world.indices[t]]), b(world.positions[world.indices[t + 1]]),
        c(world.positions[world.indices[t + 2]]);
    exact += 0.5 * glm::length(glm::cross(b - a, c - a));
  }
  for (double size : {3.0, 0.37, 0.05}) {
    const radiosity::PatchMesh m = meshPatches(accel, size);
    double area = 0.0;
    for (const radiosity::Element& e : m.elements) {
      area += e.area;
      EXPECT_LE(longestEdge(e), size * (1 + 1e-5));
    }
    EXPECT_NEAR(area / exact, 1.0, 1e-6) << size;
  }
}

TEST(RadiosityPatches, SharedVerticesStayShared) {
  // A unit square of two triangles: both split 4 times, their diagonal's points shared, so the
  // square's (4 + 1)² lattice points are each stored once.
  Scene s;
  s.objects.push_back(quadObject({0, 0, 0}, {1, 0, 0}, {0, 1, 0}));
  {
    const accel::AccelScene accel(s);
    const radiosity::PatchMesh m = meshPatches(accel, 0.36);  // √2 / 0.36 -> n = 4
    EXPECT_EQ(m.elements.size(), 2u * 16u);
    EXPECT_EQ(m.positions.size(), 25u);
    std::set<std::tuple<float, float, float>> distinct;
    for (const glm::vec3& p : m.positions) distinct.insert({p.x, p.y, p.z});
    EXPECT_EQ(distinct.size(), m.positions.size());
    // Every interior vertex is used by six elements (a regular triangulation), the corners of the
    // diagonal by one or two.
    std::map<std::uint32_t, int> uses;
    for (const radiosity::Element& e : m.elements)
      for (int k = 0; k < 3; ++k) ++uses[e.vertexIndex[std::size_t(k)]];
    int six = 0;
    for (const auto& [v, count] : uses) six += count == 6;
    EXPECT_EQ(six, 9);  // the 3 × 3 interior points of the 5 × 5 lattice
  }
  // Two triangles of different sizes on one edge: split 2 and 4 times, the edge's midpoint is the
  // same point in both and stored once; the other points of the finer split are its own.
  Scene t;
  auto mesh = std::make_shared<Mesh>();
  mesh->positions = {{0, 0, 0}, {1, 0, 0}, {0.5f, 0.5f, 0}, {0.5f, -2, 0}};
  mesh->indices = {0, 1, 2, 1, 0, 3};
  t.objects.push_back(Object{});
  t.objects.back().mesh = mesh;
  const accel::AccelScene accel(t);
  const radiosity::PatchMesh m = meshPatches(accel, 0.6);  // longest edges 1 and ~2.06: n = 2 and 4
  EXPECT_EQ(m.elements.size(), 4u + 16u);
  EXPECT_EQ(m.positions.size(), 6u + 15u - 3u);  // the two lattices less the edge's ends and midpoint
  int atMidpoint = 0;
  for (const glm::vec3& p : m.positions) atMidpoint += p == glm::vec3(0.5f, 0, 0);
  EXPECT_EQ(atMidpoint, 1);
  // Objects never share: the same square twice, side by side, has its own vertices each.
  Scene two;
  two.objects.push_back(quadObject({0, 0, 0}, {1, 0, 0}, {0, 1, 0}));
  two.objects.push_back(quadObject({1, 0, 0}, {1, 0, 0}, {0, 1, 0}));
  const accel::AccelScene accelTwo(two);
  EXPECT_EQ(meshPatches(accelTwo, 0.36).positions.size(), 50u);
}

TEST(RadiosityPatches, RadiometryAndSpheres) {
  Scene s;
  Material lamp;
  lamp.diffuse = {0.1f, 0.2f, 0.3f, 1.0f};
  lamp.emission = {2.0f, 1.0f, 0.5f, 1.0f};
  s.objects.push_back(quadObject({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, lamp));
  Object ball;
  Sphere sphere;
  sphere.radius = 0.5f;
  sphere.subdivisions = 2;
  ball.sphere = sphere;
  ball.mesh = std::make_shared<Mesh>(tessellate(sphere));
  ball.worldFromObject = glm::translate(glm::mat4(1.0f), {0, 0, 3});
  ball.material.diffuse = {0.5f, 0.6f, 0.7f, 1.0f};
  s.objects.push_back(ball);
  const accel::AccelScene accel(s);
  ASSERT_TRUE(accel.shapes()[1].isSphere);
  const radiosity::PatchMesh m = meshPatches(accel, 0.2);
  const Mesh tess = tessellate(sphere);
  double sphereArea = 0.0, tessArea = 0.0;
  std::size_t sphereElements = 0;
  for (const radiosity::Element& e : m.elements) {
    if (e.object == 0) {
      EXPECT_EQ(e.reflectance, glm::dvec3(glm::vec3(0.1f, 0.2f, 0.3f)));
      EXPECT_EQ(e.emission, glm::dvec3(2.0, 1.0, 0.5));
      EXPECT_NEAR(e.exitance().x, 2.0 * std::numbers::pi, 1e-12);  // E = π L_e
    } else {
      ++sphereElements;
      sphereArea += e.area;
      EXPECT_EQ(e.emission, glm::dvec3(0.0));
      EXPECT_EQ(e.reflectance, glm::dvec3(glm::vec3(0.5f, 0.6f, 0.7f)));
      // Outward: the element's normal points away from the centre.
      EXPECT_GT(glm::dot(e.normal, e.centroid - glm::vec3(0, 0, 3)), 0.0f);
      EXPECT_LE(longestEdge(e), 0.2 * (1 + 1e-5));
    }
  }
  std::size_t expected = 0;
  for (std::size_t t = 0; t < tess.indices.size(); t += 3) {
    const glm::dvec3 a(tess.positions[tess.indices[t]]), b(tess.positions[tess.indices[t + 1]]),
        c(tess.positions[tess.indices[t + 2]]);
    tessArea += 0.5 * glm::length(glm::cross(b - a, c - a));
    const double l = std::max({glm::distance(a, b), glm::distance(b, c), glm::distance(c, a)});
    const std::size_t n = std::size_t(std::ceil(l / 0.2));
    expected += n * n;
  }
  EXPECT_EQ(sphereElements, expected);
  EXPECT_NEAR(sphereArea / tessArea, 1.0, 1e-5);
}

}  // namespace
// A rectangle cut along its diagonal is meshed as one grid: ns x nt cells of at most patchSize per
// side, two triangles each with parallel diagonals, the area kept and the lattice shared.
TEST(RadiosityPatches, QuadsAreMeshedAsGrids) {
  Scene s;
  s.objects.push_back(quadObject({0, 0, 0}, {3, 0, 0}, {0, 1, 0}));
  accel::AccelScene accel(s);
  const radiosity::PatchMesh m = meshPatches(accel, 0.5, true);
  ASSERT_EQ(m.elements.size(), 2u * 6u * 2u);  // 6 x 2 cells
  EXPECT_EQ(m.positions.size(), 7u * 3u);
  EXPECT_EQ(radiosity::countPatches(accel, 0.5, true), m.elements.size());
  EXPECT_EQ(radiosity::countPatches(accel, 0.5, false), meshPatches(accel, 0.5, false).elements.size());
  double area = 0.0;
  for (std::size_t k = 0; k < m.elements.size(); ++k) {
    const radiosity::Element& e = m.elements[k];
    area += e.area;
    EXPECT_NEAR(e.area, 0.5 * 0.5 * 0.5, 1e-7);
    EXPECT_EQ(e.normal, glm::vec3(0, 0, 1));
    // Each cell's diagonal (its first triangle's first-to-third vertex, its second's first-to-second)
    // runs the same way in every cell.
    const glm::vec3 d = glm::normalize((k % 2 == 0 ? e.vertices[2] : e.vertices[1]) - e.vertices[0]);
    const glm::vec3 first = glm::normalize(m.elements[0].vertices[2] - m.elements[0].vertices[0]);
    EXPECT_NEAR(glm::dot(d, first), 1.0f, 1e-5f);
    EXPECT_NEAR(std::fabs(d.x * d.y), 0.5f * 0.5f / (0.5f * 0.5f + 0.5f * 0.5f), 1e-5f);  // a cell's 45° diagonal
  }
  EXPECT_NEAR(area, 3.0, 1e-6);
}

// A loader's triangles with vertices of their own (as OBJ faces and the Embree copies may be) are
// welded by position, so the elements of neighbouring triangles share their edge's points.
TEST(RadiosityPatches, TrianglesWithOwnVerticesAreWelded) {
  auto mesh = std::make_shared<Mesh>();
  mesh->positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  mesh->indices = {0, 1, 2, 3, 4, 5};
  Object o;
  o.mesh = mesh;
  Scene s;
  s.objects.push_back(o);
  accel::AccelScene accel(s);
  EXPECT_EQ(meshPatches(accel, 0.36, false).positions.size(), 25u);  // as the shared-vertex square above
  EXPECT_EQ(meshPatches(accel, 0.5, true).elements.size(), 8u);        // and paired into one 2 x 2 grid
}

// Not a quad: two triangles at an angle, or whose shared edge is not the longest of both.
TEST(RadiosityPatches, OnlyPlanarConvexPairsAreQuads) {
  auto mesh = std::make_shared<Mesh>();
  mesh->positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0.5f}};
  mesh->indices = {0, 1, 2, 0, 2, 3};
  Object o;
  o.mesh = mesh;
  Scene s;
  s.objects.push_back(o);
  accel::AccelScene accel(s);
  EXPECT_EQ(meshPatches(accel, 0.5, true).elements.size(), meshPatches(accel, 0.5, false).elements.size());
}

}  // namespace glint
