// Tests of the procedural shapes: sphere subdivision (Angel's recursive tetrahedron, and the
// icosahedron), face normals, normal averaging and unsharing. Expected values are derived in the
// comments (exact tetrahedron coordinates, Euler's formula), never taken from the code under test.
#include <glint/shapes.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <utility>

namespace glint {
namespace {

using glm::vec3;

constexpr float kTol = 1e-5f;

void expectVec3(const vec3& v, float x, float y, float z, float tol = kTol) {
  EXPECT_NEAR(v.x, x, tol);
  EXPECT_NEAR(v.y, y, tol);
  EXPECT_NEAR(v.z, z, tol);
}
void expectVec3(const vec3& v, const vec3& w, float tol = kTol) { expectVec3(v, w.x, w.y, w.z, tol); }
#define EXPECT_VEC3(v, ...)       \
  do {                            \
    SCOPED_TRACE(#v);             \
    expectVec3((v), __VA_ARGS__); \
  } while (0)

// The tetrahedron of the header / Angel: v0 = (0,0,1), v1 = (0, 2sqrt2/3, -1/3),
// v2 = (-sqrt6/3, -sqrt2/3, -1/3), v3 = (sqrt6/3, -sqrt2/3, -1/3), i.e. to six digits:
const vec3 kV0(0.0f, 0.0f, 1.0f);
const vec3 kV1(0.0f, 0.942809f, -0.333333f);
const vec3 kV2(-0.816497f, -0.471405f, -0.333333f);
const vec3 kV3(0.816497f, -0.471405f, -0.333333f);

vec3 corner(const Mesh& m, std::size_t tri, int k) { return m.positions[m.indices[3 * tri + k]]; }
vec3 cornerNormal(const Mesh& m, std::size_t tri, int k) { return m.normals[m.indices[3 * tri + k]]; }

std::size_t pow4(int n) { return std::size_t(1) << (2 * n); }

// The distinct positions of a mesh (texture seams copy vertices at the same position).
std::size_t distinctPositions(const Mesh& m) {
  std::set<std::array<float, 3>> p;
  for (const vec3& v : m.positions) p.insert({v.x, v.y, v.z});
  return p.size();
}

void expectWellFormed(const Mesh& m) {
  ASSERT_EQ(m.indices.size() % 3, 0u);
  ASSERT_EQ(m.positions.size(), m.normals.size());
  for (std::uint32_t i : m.indices) ASSERT_LT(i, m.positions.size());
}

// ---------------------------------------------------------------------------------------------
// The tetrahedron base.

TEST(SphereTetrahedron, SubdivisionZeroIsTheFourBaseTriangles) {
  // Subdivision 0 emits the four root triangles in Angel's order, with their vertex order:
  // (v0,v1,v2), (v3,v2,v1), (v0,v3,v1), (v0,v2,v3).
  for (SphereNormals normals : {SphereNormals::Vertex, SphereNormals::Face}) {
    SCOPED_TRACE(normals == SphereNormals::Vertex ? "vertex normals" : "face normals");
    Mesh m = makeSphere(1.0f, 0, SphereBase::Tetrahedron, normals);
    expectWellFormed(m);
    ASSERT_EQ(m.triangleCount(), 4u);
    const vec3 expected[4][3] = {{kV0, kV1, kV2}, {kV3, kV2, kV1}, {kV0, kV3, kV1}, {kV0, kV2, kV3}};
    for (std::size_t t = 0; t < 4; ++t)
      for (int k = 0; k < 3; ++k) {
        SCOPED_TRACE("triangle " + std::to_string(t) + " corner " + std::to_string(k));
        EXPECT_VEC3(corner(m, t, k), expected[t][k], 1e-6f);
      }
  }
}

TEST(SphereTetrahedron, SubdivisionZeroWeldsToFourVertices) {
  // Vertex normals: the 12 corners are 4 distinct points, welded into 4 vertices (Euler: 4/2+2 = 4),
  // numbered first; the texture seam's copies of some of them follow.
  Mesh m = makeSphere(1.0f, 0, SphereBase::Tetrahedron, SphereNormals::Vertex);
  EXPECT_EQ(distinctPositions(m), 4u);
  std::set<std::array<float, 3>> first;
  for (std::size_t i = 0; i < 4; ++i) first.insert({m.positions[i].x, m.positions[i].y, m.positions[i].z});
  EXPECT_EQ(first.size(), 4u);
  // Face normals: nothing is shared, 12 vertices.
  Mesh f = makeSphere(1.0f, 0, SphereBase::Tetrahedron, SphereNormals::Face);
  EXPECT_EQ(f.positions.size(), 12u);
}

TEST(SphereTetrahedron, SubdivisionZeroScalesByRadius) {
  // Radius 3: the corners are 3*v; e.g. triangle 1 is (3v3, 3v2, 3v1) = ((2.449491, -1.414215,
  // -0.999999), (-2.449491, -1.414215, -0.999999), (0, 2.828427, -0.999999)).
  Mesh m = makeSphere(3.0f, 0, SphereBase::Tetrahedron, SphereNormals::Vertex);
  ASSERT_EQ(m.triangleCount(), 4u);
  EXPECT_VEC3(corner(m, 1, 0), 2.449491f, -1.414215f, -0.999999f);
  EXPECT_VEC3(corner(m, 1, 1), -2.449491f, -1.414215f, -0.999999f);
  EXPECT_VEC3(corner(m, 1, 2), 0.0f, 2.828427f, -0.999999f);
}

TEST(SphereTetrahedron, SubdivisionOneChildOrder) {
  // divide(a,b,c) with m_ab = unit(a+b), m_ac = unit(a+c), m_bc = unit(b+c) emits
  // (a,m_ab,m_ac), (c,m_ac,m_bc), (b,m_bc,m_ab), (m_ab,m_bc,m_ac). For the first root (v0,v1,v2):
  //   v0+v1 = (0, 2sqrt2/3, 2/3), |.|^2 = 8/9 + 4/9 = 4/3: m01 = (0, sqrt(2/3), 1/sqrt3)
  //         = (0, 0.816497, 0.577350)
  //   v0+v2 = (-sqrt6/3, -sqrt2/3, 2/3), |.|^2 = 6/9+2/9+4/9 = 4/3: m02 = (-sqrt2/2, -sqrt6/6, 1/sqrt3)
  //         = (-0.707107, -0.408248, 0.577350)
  //   v1+v2 = (-sqrt6/3, sqrt2/3, -2/3), same length: m12 = (-0.707107, 0.408248, -0.577350)
  const vec3 m01(0.0f, 0.816497f, 0.577350f);
  const vec3 m02(-0.707107f, -0.408248f, 0.577350f);
  const vec3 m12(-0.707107f, 0.408248f, -0.577350f);
  Mesh m = makeSphere(1.0f, 1, SphereBase::Tetrahedron, SphereNormals::Vertex);
  ASSERT_EQ(m.triangleCount(), 16u);
  const vec3 expected[4][3] = {{kV0, m01, m02}, {kV2, m02, m12}, {kV1, m12, m01}, {m01, m12, m02}};
  for (std::size_t t = 0; t < 4; ++t)
    for (int k = 0; k < 3; ++k) {
      SCOPED_TRACE("triangle " + std::to_string(t) + " corner " + std::to_string(k));
      EXPECT_VEC3(corner(m, t, k), expected[t][k], 2e-6f);
    }
}

TEST(SphereTetrahedron, TriangleCountIsFourTimesFourToTheN) {
  // Each subdivision splits every triangle into 4: T = 4 * 4^n.
  for (int n = 0; n <= 6; ++n) {
    SCOPED_TRACE(n);
    EXPECT_EQ(makeSphere(1.0f, n, SphereBase::Tetrahedron, SphereNormals::Vertex).triangleCount(), 4 * pow4(n));
    EXPECT_EQ(makeSphere(1.0f, n, SphereBase::Tetrahedron, SphereNormals::Face).triangleCount(), 4 * pow4(n));
  }
}

TEST(SphereIcosahedron, TriangleCountIsTwentyTimesFourToTheN) {
  for (int n = 0; n <= 5; ++n) {
    SCOPED_TRACE(n);
    EXPECT_EQ(makeSphere(1.0f, n, SphereBase::Icosahedron, SphereNormals::Vertex).triangleCount(), 20 * pow4(n));
    EXPECT_EQ(makeSphere(1.0f, n, SphereBase::Icosahedron, SphereNormals::Face).triangleCount(), 20 * pow4(n));
  }
}

TEST(SphereIcosahedron, BaseVerticesAreTheNormalizedGoldenRectangles) {
  // Subdivision 0: 12 welded vertices, each a cyclic permutation of (0, ±1, ±φ)/sqrt(1+φ²):
  // sorted absolute coordinates (0, 0.525731, 0.850651) since 1/sqrt(1+φ²) = 0.52573111 and
  // φ/sqrt(1+φ²) = 0.85065081.
  Mesh m = makeSphere(1.0f, 0, SphereBase::Icosahedron, SphereNormals::Vertex);
  ASSERT_EQ(distinctPositions(m), 12u);  // and the texture seam's copies of some
  for (const vec3& p : m.positions) {
    float a[3] = {std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)};
    std::sort(a, a + 3);
    EXPECT_NEAR(a[0], 0.0f, kTol);
    EXPECT_NEAR(a[1], 0.525731f, kTol);
    EXPECT_NEAR(a[2], 0.850651f, kTol);
  }
  // Every edge of a regular icosahedron inscribed in the unit sphere has length
  // 2/sqrt(1+φ²) = 1.05146222.
  for (std::size_t t = 0; t < m.triangleCount(); ++t)
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(glm::length(corner(m, t, k) - corner(m, t, (k + 1) % 3)), 1.051462f, kTol);
}

// ---------------------------------------------------------------------------------------------
// Properties of every sphere.

struct SphereCase {
  SphereBase base;
  int subdivisions;
  float radius;
};
const SphereCase kCases[] = {
    {SphereBase::Tetrahedron, 0, 1.0f}, {SphereBase::Tetrahedron, 1, 2.5f}, {SphereBase::Tetrahedron, 3, 0.5f},
    {SphereBase::Tetrahedron, 5, 1.0f}, {SphereBase::Icosahedron, 0, 1.0f}, {SphereBase::Icosahedron, 2, 4.0f},
    {SphereBase::Icosahedron, 4, 1.0f},
};
std::string describe(const SphereCase& c) {
  return std::string(c.base == SphereBase::Tetrahedron ? "tetrahedron" : "icosahedron") + " n=" +
         std::to_string(c.subdivisions) + " r=" + std::to_string(c.radius);
}

TEST(SphereProperties, VerticesLieOnTheSphere) {
  // |p| = radius (the tetrahedron's six-digit base vertices are off by < 5e-7).
  for (const SphereCase& c : kCases)
    for (SphereNormals normals : {SphereNormals::Vertex, SphereNormals::Face}) {
      SCOPED_TRACE(describe(c));
      Mesh m = makeSphere(c.radius, c.subdivisions, c.base, normals);
      expectWellFormed(m);
      for (const vec3& p : m.positions) ASSERT_NEAR(glm::length(p), c.radius, kTol * c.radius);
    }
}

TEST(SphereProperties, EveryTriangleIsCounterClockwiseFromOutside) {
  // CCW seen from outside <=> the right-handed face normal cross(b-a, c-a) points away from the
  // centre: n . centroid > 0. For these near-regular triangles it is in fact close to radial
  // (cos > 0.9), which also catches a flipped or scrambled child.
  for (const SphereCase& c : kCases)
    for (SphereNormals normals : {SphereNormals::Vertex, SphereNormals::Face}) {
      SCOPED_TRACE(describe(c));
      Mesh m = makeSphere(c.radius, c.subdivisions, c.base, normals);
      for (std::size_t t = 0; t < m.triangleCount(); ++t) {
        vec3 a = corner(m, t, 0), b = corner(m, t, 1), d = corner(m, t, 2);
        vec3 n = glm::normalize(glm::cross(b - a, d - a));
        vec3 centroidDir = glm::normalize(a + b + d);
        ASSERT_GT(glm::dot(n, centroidDir), 0.9f) << "triangle " << t;
      }
    }
}

TEST(SphereProperties, VertexNormalsAreUnitAndRadial) {
  // SphereNormals::Vertex: n = p / radius, |n| = 1.
  for (const SphereCase& c : kCases) {
    SCOPED_TRACE(describe(c));
    Mesh m = makeSphere(c.radius, c.subdivisions, c.base, SphereNormals::Vertex);
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
      ASSERT_NEAR(glm::length(m.normals[i]), 1.0f, kTol) << "vertex " << i;
      vec3 expected = m.positions[i] / c.radius;
      ASSERT_NEAR(m.normals[i].x, expected.x, kTol) << "vertex " << i;
      ASSERT_NEAR(m.normals[i].y, expected.y, kTol) << "vertex " << i;
      ASSERT_NEAR(m.normals[i].z, expected.z, kTol) << "vertex " << i;
    }
  }
}

TEST(SphereProperties, FaceNormalsModeGivesEachTriangleItsOwnNormal) {
  // SphereNormals::Face: three unshared vertices per triangle, all three normals equal to the
  // triangle's unit face normal normalize(cross(b-a, c-a)) (computed here independently).
  for (const SphereCase& c : kCases) {
    SCOPED_TRACE(describe(c));
    Mesh m = makeSphere(c.radius, c.subdivisions, c.base, SphereNormals::Face);
    ASSERT_EQ(m.positions.size(), 3 * m.triangleCount());
    std::set<std::uint32_t> used(m.indices.begin(), m.indices.end());
    ASSERT_EQ(used.size(), m.indices.size()) << "a vertex is shared";
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
      vec3 a = corner(m, t, 0), b = corner(m, t, 1), d = corner(m, t, 2);
      vec3 expected = glm::normalize(glm::cross(b - a, d - a));
      for (int k = 0; k < 3; ++k) {
        vec3 n = cornerNormal(m, t, k);
        ASSERT_NEAR(n.x, expected.x, kTol) << "triangle " << t;
        ASSERT_NEAR(n.y, expected.y, kTol) << "triangle " << t;
        ASSERT_NEAR(n.z, expected.z, kTol) << "triangle " << t;
      }
    }
  }
}

TEST(SphereTetrahedron, FaceNormalOfBaseTriangleIsMinusTheOppositeVertex) {
  // In a regular tetrahedron centred at 0 the face opposite v_k has outward normal -v_k.
  // Triangle 0 (v0,v1,v2) is opposite v3: normal -v3 = (-0.816497, 0.471405, 0.333333).
  // Triangle 1 (v3,v2,v1) is opposite v0: normal (0,0,-1).
  Mesh m = makeSphere(2.0f, 0, SphereBase::Tetrahedron, SphereNormals::Face);
  ASSERT_EQ(m.triangleCount(), 4u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_VEC3(cornerNormal(m, 0, k), -0.816497f, 0.471405f, 0.333333f);
    EXPECT_VEC3(cornerNormal(m, 1, k), 0.0f, 0.0f, -1.0f);
  }
}

// Closed triangulated sphere (genus 0): V - E + F = 2 with E = 3F/2, so V = F/2 + 2 positions
// (the texture seam's copies of some of them come on top).
TEST(SphereProperties, VertexNormalSpheresAreWeldedPerEuler) {
  // Tetrahedron n: F = 4*4^n, V = 2*4^n + 2 (n=0: 4, n=1: 10, n=2: 34, n=3: 130, ...).
  for (int n = 0; n <= 6; ++n) {
    SCOPED_TRACE("tetrahedron n=" + std::to_string(n));
    Mesh m = makeSphere(1.0f, n, SphereBase::Tetrahedron, SphereNormals::Vertex);
    EXPECT_EQ(distinctPositions(m), 2 * pow4(n) + 2);
  }
  // Icosahedron n: F = 20*4^n, V = 10*4^n + 2 (n=0: 12, n=1: 42, n=2: 162, ...).
  for (int n = 0; n <= 5; ++n) {
    SCOPED_TRACE("icosahedron n=" + std::to_string(n));
    Mesh m = makeSphere(1.0f, n, SphereBase::Icosahedron, SphereNormals::Vertex);
    EXPECT_EQ(distinctPositions(m), 10 * pow4(n) + 2);
  }
}

TEST(SphereProperties, WeldedSphereIsAClosedConsistentlyOrientedManifold) {
  // Welding done right leaves every directed edge (i,j) exactly once and its reverse (j,i) exactly
  // once: each edge is shared by two triangles that traverse it in opposite directions.
  for (const SphereCase& c : kCases) {
    SCOPED_TRACE(describe(c));
    Mesh m = makeSphere(c.radius, c.subdivisions, c.base, SphereNormals::Vertex);
    // By position: the texture seam's copies of a vertex are the same point.
    std::map<std::array<float, 3>, std::uint32_t> id;
    auto idOf = [&](std::uint32_t v) {
      const vec3& p = m.positions[v];
      return id.try_emplace({p.x, p.y, p.z}, std::uint32_t(id.size())).first->second;
    };
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
    for (std::size_t t = 0; t < m.triangleCount(); ++t)
      for (int k = 0; k < 3; ++k) ++directed[{idOf(m.indices[3 * t + k]), idOf(m.indices[3 * t + (k + 1) % 3])}];
    EXPECT_EQ(directed.size(), 3 * m.triangleCount());
    for (const auto& [edge, count] : directed) {
      ASSERT_EQ(count, 1) << "edge " << edge.first << "-" << edge.second;
      auto reverse = directed.find({edge.second, edge.first});
      ASSERT_NE(reverse, directed.end()) << "open edge " << edge.first << "-" << edge.second;
    }
  }
}

TEST(SphereProperties, WeldedVerticesAreDistinctPoints) {
  // No two welded vertices of a sphere may be (nearly) the same point: the minimum spacing on a
  // subdivided tetrahedron n=4 is far above 1e-4 (1024 triangles on a unit sphere). The texture
  // seam's copies are the very same point, with other texture coordinates.
  Mesh m = makeSphere(1.0f, 4, SphereBase::Tetrahedron, SphereNormals::Vertex);
  for (std::size_t i = 0; i < m.positions.size(); ++i)
    for (std::size_t j = i + 1; j < m.positions.size(); ++j) {
      if (m.positions[i] == m.positions[j]) {
        ASSERT_NE(m.texcoords[i], m.texcoords[j]) << i << " " << j;
        continue;
      }
      ASSERT_GT(glm::length(m.positions[i] - m.positions[j]), 1e-4f) << i << " " << j;
    }
}

// ---------------------------------------------------------------------------------------------
// Normal helpers.

TEST(ShapeNormals, FaceNormalOfSimpleTriangles) {
  // cross((1,0,0),(0,1,0)) = (0,0,1); the length does not matter; reversed order flips it.
  EXPECT_VEC3(faceNormal(vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0)), 0.0f, 0.0f, 1.0f);
  EXPECT_VEC3(faceNormal(vec3(0, 0, 0), vec3(3, 0, 0), vec3(0, 5, 0)), 0.0f, 0.0f, 1.0f);
  EXPECT_VEC3(faceNormal(vec3(0, 0, 0), vec3(0, 1, 0), vec3(1, 0, 0)), 0.0f, 0.0f, -1.0f);
  // (1,0,0),(0,1,0),(0,0,1): cross((-1,1,0),(-1,0,1)) = (1,1,1) -> (1,1,1)/sqrt3 = 0.577350 each.
  EXPECT_VEC3(faceNormal(vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 0, 1)), 0.577350f, 0.577350f, 0.577350f);
}

TEST(ShapeNormals, FaceNormalOfDegenerateTriangleIsZero) {
  // Collinear points and coincident points have a zero cross product: the normal is (0,0,0).
  EXPECT_VEC3(faceNormal(vec3(0, 0, 0), vec3(1, 1, 1), vec3(2, 2, 2)), 0.0f, 0.0f, 0.0f, 0.0f);
  EXPECT_VEC3(faceNormal(vec3(1, 2, 3), vec3(1, 2, 3), vec3(4, 5, 6)), 0.0f, 0.0f, 0.0f, 0.0f);
  EXPECT_VEC3(faceNormal(vec3(1, 2, 3), vec3(1, 2, 3), vec3(1, 2, 3)), 0.0f, 0.0f, 0.0f, 0.0f);
}

// A 3x3 grid of points in the z = 0 plane (spacing 1), 8 CCW triangles seen from +z.
Mesh flatGrid() {
  Mesh m;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) {
      m.positions.push_back(vec3(float(x), float(y), 0.0f));
      m.normals.push_back(vec3(1.0f, 0.0f, 0.0f));  // deliberately wrong, to be replaced
    }
  for (std::uint32_t y = 0; y < 2; ++y)
    for (std::uint32_t x = 0; x < 2; ++x) {
      std::uint32_t i = y * 3 + x;
      m.indices.insert(m.indices.end(), {i, i + 1, i + 4, i, i + 4, i + 3});
    }
  return m;
}

TEST(ShapeNormals, AverageNormalsOnFlatGridIsPlusZ) {
  // Every face normal is cross((1,0,0),(1,1,0)) direction (0,0,1); any average of them is (0,0,1).
  Mesh m = flatGrid();
  averageNormals(m);
  ASSERT_EQ(m.normals.size(), 9u);
  for (const vec3& n : m.normals) EXPECT_VEC3(n, 0.0f, 0.0f, 1.0f);
}

TEST(ShapeNormals, AverageNormalsIsAreaWeightedAndByPosition) {
  // Two triangles hinged on the edge (0,0,0)-(0,1,0), stored unshared (6 vertices) so the average
  // must go by position, not by index:
  //   A = (0,0,0),(1,0,0),(0,1,0): cross = (0,0,1), area 1/2;
  //   B = (0,0,0),(0,1,0),(0,0,2): cross((0,1,0),(0,0,2)) = (2,0,0), area 1.
  // Area-weighted sum at the hinge points: (2,0,1) -> (2,0,1)/sqrt5 = (0.894427, 0, 0.447214)
  // (an unweighted average would give (1,0,1)/sqrt2). Non-hinge points keep their face's normal:
  // (1,0,0) -> (0,0,1); (0,0,2) -> (1,0,0).
  Mesh m;
  m.positions = {vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 0, 0), vec3(0, 1, 0), vec3(0, 0, 2)};
  m.normals.assign(6, vec3(0, 1, 0));
  m.indices = {0, 1, 2, 3, 4, 5};
  averageNormals(m);
  ASSERT_EQ(m.normals.size(), 6u);
  for (int i : {0, 2, 3, 4}) {
    SCOPED_TRACE(i);
    EXPECT_VEC3(m.normals[i], 0.894427f, 0.0f, 0.447214f);
  }
  EXPECT_VEC3(m.normals[1], 0.0f, 0.0f, 1.0f);
  EXPECT_VEC3(m.normals[5], 1.0f, 0.0f, 0.0f);
}

TEST(ShapeNormals, AverageNormalsOfSphereAreNearlyRadial) {
  // On a welded icosphere n=3 every vertex is surrounded by 5 or 6 nearly equal triangles; the
  // averaged normal is within a fraction of a degree of p/|p| (cos > 0.9999).
  Mesh m = makeSphere(2.0f, 3, SphereBase::Icosahedron, SphereNormals::Vertex);
  for (vec3& n : m.normals) n = vec3(0.0f);
  averageNormals(m);
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    ASSERT_NEAR(glm::length(m.normals[i]), 1.0f, kTol);
    ASSERT_GT(glm::dot(m.normals[i], glm::normalize(m.positions[i])), 0.9999f) << i;
  }
}

TEST(ShapeNormals, WithFaceNormalsUnshares) {
  // A unit quad (0,0,0),(1,0,0),(1,1,0),(0,1,0) as two CCW triangles sharing 2 vertices:
  // 4 vertices in, 6 out, indices 0..5 in order, every normal (0,0,1), corners preserved.
  Mesh q;
  q.positions = {vec3(0, 0, 0), vec3(1, 0, 0), vec3(1, 1, 0), vec3(0, 1, 0)};
  q.normals.assign(4, vec3(1, 0, 0));
  q.indices = {0, 1, 2, 0, 2, 3};
  Mesh u = withFaceNormals(q);
  ASSERT_EQ(u.positions.size(), 6u);
  ASSERT_EQ(u.normals.size(), 6u);
  ASSERT_EQ(u.indices.size(), 6u);
  for (std::uint32_t i = 0; i < 6; ++i) EXPECT_EQ(u.indices[i], i);
  const vec3 expected[6] = {vec3(0, 0, 0), vec3(1, 0, 0), vec3(1, 1, 0), vec3(0, 0, 0), vec3(1, 1, 0), vec3(0, 1, 0)};
  for (int i = 0; i < 6; ++i) {
    SCOPED_TRACE(i);
    EXPECT_VEC3(u.positions[i], expected[i]);
    EXPECT_VEC3(u.normals[i], 0.0f, 0.0f, 1.0f);
  }
}

TEST(ShapeNormals, WithFaceNormalsOfWeldedSphereMatchesFaceMode) {
  // Unsharing a welded tetrahedron n=2 sphere (34 vertices, 64 triangles) gives 192 vertices; the
  // result has the same corners and normals as makeSphere's face-normal mode (both emit the
  // same triangles in the same order).
  Mesh welded = makeSphere(1.5f, 2, SphereBase::Tetrahedron, SphereNormals::Vertex);
  ASSERT_EQ(distinctPositions(welded), 34u);
  Mesh u = withFaceNormals(welded);
  Mesh f = makeSphere(1.5f, 2, SphereBase::Tetrahedron, SphereNormals::Face);
  ASSERT_EQ(u.positions.size(), 192u);
  ASSERT_EQ(u.triangleCount(), 64u);
  ASSERT_EQ(f.triangleCount(), 64u);
  for (std::size_t t = 0; t < 64; ++t)
    for (int k = 0; k < 3; ++k) {
      SCOPED_TRACE("triangle " + std::to_string(t));
      EXPECT_VEC3(corner(u, t, k), corner(welded, t, k));
      EXPECT_VEC3(corner(u, t, k), corner(f, t, k));
      EXPECT_VEC3(cornerNormal(u, t, k), cornerNormal(f, t, k));
    }
}

TEST(ShapeNormals, WithFaceNormalsDegenerateTriangleGetsZeroNormal) {
  // A degenerate triangle keeps its zero face normal rather than a made-up one.
  Mesh d;
  d.positions = {vec3(0, 0, 0), vec3(1, 1, 1), vec3(2, 2, 2)};
  d.normals.assign(3, vec3(0, 0, 1));
  d.indices = {0, 1, 2};
  Mesh u = withFaceNormals(d);
  ASSERT_EQ(u.normals.size(), 3u);
  for (const vec3& n : u.normals) EXPECT_VEC3(n, 0.0f, 0.0f, 0.0f, 0.0f);
}

}  // namespace
}  // namespace glint

namespace glint {
namespace {

// tessellate(): the exact sphere's triangles for the triangle backends.
TEST(Tessellate, SphereAroundItsCentreWithItsNormals) {
  Sphere s;
  s.center = {1.0f, -2.0f, 0.5f};
  s.radius = 2.0f;
  s.subdivisions = 1;
  const Mesh m = tessellate(s);
  EXPECT_EQ(m.triangleCount(), sphereTriangles(1, SphereBase::Tetrahedron));
  EXPECT_EQ(m.triangleCount(), 16u);  // 4 * 4^1
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    const vec3 r = m.positions[i] - s.center;
    EXPECT_NEAR(glm::length(r), 2.0f, 1e-5f);
    const vec3 n = r / 2.0f;  // vertex normals: the true sphere normal
    EXPECT_VEC3(m.normals[i], n.x, n.y, n.z, 1e-5f);
  }
  // At the origin it is makeSphere's mesh, vertex for vertex.
  Sphere o;
  o.subdivisions = 2;
  o.base = SphereBase::Icosahedron;
  const Mesh a = tessellate(o), b = makeSphere(1.0f, 2, SphereBase::Icosahedron, SphereNormals::Vertex);
  EXPECT_EQ(sphereTriangles(2, SphereBase::Icosahedron), 320u);
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.normals, b.normals);
  EXPECT_EQ(a.indices, b.indices);
  o.normals = ShapeNormals::Face;
  const Mesh f = tessellate(o), g = makeSphere(1.0f, 2, SphereBase::Icosahedron, SphereNormals::Face);
  EXPECT_EQ(f.normals, g.normals);
  o.normals = ShapeNormals::Averaged;
  o.creaseAngle = 30.0f;
  const Mesh s30 = tessellate(o), t30 = smoothNormals(b, 30.0f);
  EXPECT_EQ(s30.normals, t30.normals);
}

}  // namespace
}  // namespace glint
