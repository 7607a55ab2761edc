// Tests of the closed procedural solids: cube, cylinder, cone, torus and the spheres. Every expected
// value is derived in the comments (face planes, analytic normals, the exact volume of the inscribed
// polyhedron by the divergence theorem), never taken from the code under test.
#include <glint/shapes.h>

#include <gtest/gtest.h>

#include "scene/mesh_checks.h"

#include <cmath>
#include <map>
#include <set>
#include <string>

namespace glint {
namespace {

using glm::vec3;
using testing::closedProblem;
using testing::openEdges;
using testing::signedVolume;
using testing::surfaceArea;

constexpr double kPi = 3.14159265358979323846;
constexpr float kTol = 1e-5f;

using testing::corner;
using testing::cornerNormal;
using testing::expectVec3;
vec3 triangleNormal(const Mesh& m, std::size_t tri) {
  return glm::normalize(glm::cross(corner(m, tri, 1) - corner(m, tri, 0), corner(m, tri, 2) - corner(m, tri, 0)));
}

void expectWellFormed(const Mesh& m) {
  ASSERT_EQ(m.indices.size() % 3, 0u);
  ASSERT_EQ(m.positions.size(), m.normals.size());
  for (std::uint32_t i : m.indices) ASSERT_LT(i, m.positions.size());
  for (const vec3& n : m.normals) ASSERT_NEAR(glm::length(n), 1.0f, kTol);
  EXPECT_EQ(m.droppedTriangles, 0u);
}

// Every triangle's winding agrees with its vertex normals: counter-clockwise seen from the side the
// normals point to.
void expectWindingMatchesNormals(const Mesh& m, float minCos) {
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    vec3 n = triangleNormal(m, t);
    for (int k = 0; k < 3; ++k) ASSERT_GT(glm::dot(n, cornerNormal(m, t, k)), minCos) << "triangle " << t << " corner " << k;
  }
}

// The area of the regular s-gon inscribed in a circle of radius r: s/2 r^2 sin(2 pi / s).
double polygonArea(double r, int s) { return 0.5 * s * r * r * std::sin(2.0 * kPi / s); }

// ---------------------------------------------------------------------------------------------
// Cube.

TEST(Cube, TwelveTrianglesOnTwentyFourVerticesAtTheCorners) {
  // Size 2 spans [-1, 1]^3: 6 faces x 4 unshared vertices, every coordinate +-1, 8 distinct points.
  Mesh m = makeCube(vec3(2.0f));
  expectWellFormed(m);
  EXPECT_EQ(m.triangleCount(), 12u);
  EXPECT_EQ(m.positions.size(), 24u);
  std::set<testing::PointKey> distinct;
  for (const vec3& p : m.positions) {
    for (int a = 0; a < 3; ++a) EXPECT_EQ(std::fabs(p[a]), 1.0f);
    distinct.insert(testing::pointKey(p));
  }
  EXPECT_EQ(distinct.size(), 8u);
}

TEST(Cube, FaceNormalsAreTheSixAxesAndEachVertexLiesOnItsFacePlane) {
  // A box of size (1, 2, 3): the face with normal +-e_a is the plane n . p = size_a / 2, so
  // n . p is 0.5 on the x faces, 1 on the y faces, 1.5 on the z faces; 4 vertices per direction.
  const vec3 size(1.0f, 2.0f, 3.0f);
  Mesh m = makeCube(size);
  expectWellFormed(m);
  std::map<std::pair<int, float>, int> perDirection;
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    const vec3& n = m.normals[i];
    int axis = -1;
    for (int a = 0; a < 3; ++a)
      if (std::fabs(n[a]) == 1.0f) axis = a;
    ASSERT_GE(axis, 0) << "normal of vertex " << i << " is not an axis";
    EXPECT_EQ(glm::length(n), 1.0f);
    EXPECT_FLOAT_EQ(glm::dot(n, m.positions[i]), 0.5f * size[axis]) << "vertex " << i;
    ++perDirection[{axis, n[axis]}];
  }
  EXPECT_EQ(perDirection.size(), 6u);
  for (const auto& [dir, count] : perDirection) EXPECT_EQ(count, 4) << "axis " << dir.first << " sign " << dir.second;
}

TEST(Cube, TrianglesAreCounterClockwiseOutwardWithHalfAFaceOfAreaEach) {
  // Each triangle's cross product points along its vertices' face normal (dot = 1 exactly for an
  // axis-aligned face), and is half a face: (1,2,3) has x faces of 2*3 = 6, y faces of 3*1 = 3 and
  // z faces of 1*2 = 2. Total area 2 (6 + 3 + 2) = 22.
  const vec3 size(1.0f, 2.0f, 3.0f);
  Mesh m = makeCube(size);
  expectWindingMatchesNormals(m, 0.999999f);
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    vec3 n = cornerNormal(m, t, 0);
    int axis = std::fabs(n.x) == 1.0f ? 0 : std::fabs(n.y) == 1.0f ? 1 : 2;
    float faceArea = size[(axis + 1) % 3] * size[(axis + 2) % 3];
    float area = 0.5f * glm::length(glm::cross(corner(m, t, 1) - corner(m, t, 0), corner(m, t, 2) - corner(m, t, 0)));
    EXPECT_FLOAT_EQ(area, 0.5f * faceArea) << "triangle " << t;
  }
  EXPECT_NEAR(surfaceArea(m), 22.0, 1e-9);
}

TEST(Cube, ClosedWithVolumeSizeCubed) {
  // Divergence theorem: a closed, outward box of (1, 2, 3) has signed volume 6; a cube of 2, 8.
  Mesh box = makeCube(vec3(1.0f, 2.0f, 3.0f));
  EXPECT_EQ(closedProblem(box), "");
  EXPECT_NEAR(signedVolume(box), 6.0, 1e-9);
  Mesh cube = makeCube(vec3(2.0f));
  EXPECT_EQ(closedProblem(cube), "");
  EXPECT_NEAR(signedVolume(cube), 8.0, 1e-9);
}

// ---------------------------------------------------------------------------------------------
// Cylinder.

TEST(Cylinder, CountsClosedAndOpen) {
  // Closed: 2s side triangles + 2 fans of s = 4s; vertices 2s on the side + 2 (s + 1) for the caps
  // + 2 copies of the first side column at the texture seam (s = 0).
  // Open: 2s triangles on 2s + 2 vertices.
  Mesh c = makeCylinder(1.0f, 2.0f, 16, false);
  expectWellFormed(c);
  EXPECT_EQ(c.triangleCount(), 64u);
  EXPECT_EQ(c.positions.size(), 68u);
  Mesh o = makeCylinder(1.0f, 2.0f, 16, true);
  expectWellFormed(o);
  EXPECT_EQ(o.triangleCount(), 32u);
  EXPECT_EQ(o.positions.size(), 34u);
}

TEST(Cylinder, FourSegmentsByHand) {
  // r = 1, h = 2, s = 4: side vertices at phi = 0 are (1, -1, 0) and (1, 1, 0) with normal (1, 0, 0).
  // The first side triangle (b0, t0, t1) = (1,-1,0), (1,1,0), (0,1,1):
  // cross((0,2,0), (-1,2,1)) = (2, 0, 2): face normal (0.707107, 0, 0.707107), outward at 45 degrees.
  Mesh m = makeCylinder(1.0f, 2.0f, 4, true);
  EXPECT_VEC3(corner(m, 0, 0), 1.0f, -1.0f, 0.0f);
  EXPECT_VEC3(corner(m, 0, 1), 1.0f, 1.0f, 0.0f);
  EXPECT_VEC3(corner(m, 0, 2), 0.0f, 1.0f, 1.0f);
  EXPECT_VEC3(cornerNormal(m, 0, 0), 1.0f, 0.0f, 0.0f);
  EXPECT_VEC3(cornerNormal(m, 0, 2), 0.0f, 0.0f, 1.0f);
  EXPECT_VEC3(triangleNormal(m, 0), 0.707107f, 0.0f, 0.707107f);
}

TEST(Cylinder, SideNormalsAreRadialAndCapsFaceAlongTheAxis) {
  // Side: n = (x, 0, z) / r, |y| = h / 2, on the circle x^2 + z^2 = r^2. Caps: n = (0, +-1, 0) at
  // y = +-h/2 (same sign), inside the disc.
  const float r = 0.7f, h = 1.9f;
  Mesh m = makeCylinder(r, h, 40, false);
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    SCOPED_TRACE("vertex " + std::to_string(i));
    const vec3 &p = m.positions[i], &n = m.normals[i];
    EXPECT_NEAR(std::fabs(p.y), 0.5f * h, 1e-6f);
    if (n.y == 0.0f) {
      EXPECT_NEAR(std::hypot(p.x, p.z), r, 1e-6f);
      EXPECT_VEC3(n, p.x / r, 0.0f, p.z / r, 1e-6f);
    } else {
      EXPECT_VEC3(n, 0.0f, p.y > 0.0f ? 1.0f : -1.0f, 0.0f, 0.0f);
      EXPECT_LE(std::hypot(p.x, p.z), r * (1.0f + 1e-6f));
    }
  }
  // Side triangles meet the vertex normals at cos(pi / s) at most; caps exactly.
  expectWindingMatchesNormals(m, float(std::cos(kPi / 40)) - 1e-5f);
}

TEST(Cylinder, ClosedWithThePrismVolume) {
  // The inscribed prism: V = s/2 r^2 sin(2 pi/s) h exactly; for r = 0.5, h = 3, s = 24:
  // 12 * 0.25 * sin(15 deg) * 3 = 2.329371. Against pi r^2 h = 2.356194 the ratio is
  // sin(x)/x with x = 2 pi / s, so pi r^2 h (1 - x^2/6) <= V <= pi r^2 h.
  const float r = 0.5f, h = 3.0f;
  const int s = 24;
  Mesh m = makeCylinder(r, h, s, false);
  EXPECT_EQ(closedProblem(m), "");
  double v = signedVolume(m), exact = polygonArea(r, s) * h, analytic = kPi * r * r * h, x = 2 * kPi / s;
  EXPECT_NEAR(exact, 2.329371, 1e-6);
  EXPECT_NEAR(v, exact, 1e-6 * exact);
  EXPECT_LE(v, analytic);
  EXPECT_GE(v, analytic * (1 - x * x / 6));
}

TEST(Cylinder, OpenHasTwoBoundaryRings) {
  // Without caps the two rings of s edges each are open; every side edge is shared.
  Mesh m = makeCylinder(1.0f, 1.0f, 12, true);
  EXPECT_EQ(openEdges(m), 24u);
  EXPECT_NE(closedProblem(m), "");
}

// ---------------------------------------------------------------------------------------------
// Cone.

TEST(Cone, CountsClosedAndOpen) {
  // Closed: s side triangles + a fan of s; vertices s (base ring) + s (split apex) + s + 1 (cap)
  // + 1 copy of base ring vertex 0 at the texture seam (s = 0).
  Mesh c = makeCone(1.0f, 2.0f, 16, false);
  expectWellFormed(c);
  EXPECT_EQ(c.triangleCount(), 32u);
  EXPECT_EQ(c.positions.size(), 50u);
  Mesh o = makeCone(1.0f, 2.0f, 16, true);
  expectWellFormed(o);
  EXPECT_EQ(o.triangleCount(), 16u);
  EXPECT_EQ(o.positions.size(), 33u);
}

TEST(Cone, FourSegmentsByHand) {
  // r = 1, h = 2, s = 4. Base vertex phi = 0 at (1, -1, 0): normal (h cos, r, h sin) / sqrt(h^2 + r^2)
  // = (2, 1, 0) / sqrt5 = (0.894427, 0.447214, 0). The first triangle's apex (0, 1, 0) carries the
  // normal at phi = 45 deg: (2 cos45, 1, 2 sin45) / sqrt5 = (0.632456, 0.447214, 0.632456).
  // Triangle (b0, apex, b1) = (1,-1,0), (0,1,0), (0,-1,1): cross((-1,2,0), (-1,0,1)) = (2, 1, 2),
  // face normal (2, 1, 2) / 3, outward.
  Mesh m = makeCone(1.0f, 2.0f, 4, true);
  EXPECT_VEC3(corner(m, 0, 0), 1.0f, -1.0f, 0.0f);
  EXPECT_VEC3(corner(m, 0, 1), 0.0f, 1.0f, 0.0f);
  EXPECT_VEC3(corner(m, 0, 2), 0.0f, -1.0f, 1.0f);
  EXPECT_VEC3(cornerNormal(m, 0, 0), 0.894427f, 0.447214f, 0.0f);
  EXPECT_VEC3(cornerNormal(m, 0, 1), 0.632456f, 0.447214f, 0.632456f);
  EXPECT_VEC3(cornerNormal(m, 0, 2), 0.0f, 0.447214f, 0.894427f);
  EXPECT_VEC3(triangleNormal(m, 0), 0.666667f, 0.333333f, 0.666667f);
}

TEST(Cone, SideNormalsAreAnalyticAndPerpendicularToTheGenerators) {
  // Base ring vertex at angle phi (cos = x/r, sin = z/r): n = (h cos, r, h sin) / sqrt(h^2 + r^2),
  // perpendicular to the generator towards the apex (-r cos, h, -r sin). A side triangle's apex
  // normal has the same y = r / sqrt(h^2 + r^2) and the horizontal direction of the bisector of its
  // two base vertices, normalize(b_i + b_i+1) in x-z. The base cap: (0, -1, 0).
  const float r = 0.7f, h = 1.9f;
  const float len = std::sqrt(h * h + r * r);
  Mesh m = makeCone(r, h, 40, false);
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    SCOPED_TRACE("triangle " + std::to_string(t));
    if (cornerNormal(m, t, 0).y == -1.0f) {  // cap
      for (int k = 0; k < 3; ++k) {
        EXPECT_VEC3(cornerNormal(m, t, k), 0.0f, -1.0f, 0.0f, 0.0f);
        EXPECT_FLOAT_EQ(corner(m, t, k).y, -0.5f * h);
      }
      continue;
    }
    vec3 b0 = corner(m, t, 0), apex = corner(m, t, 1), b1 = corner(m, t, 2);
    EXPECT_VEC3(apex, 0.0f, 0.5f * h, 0.0f, 0.0f);
    for (const vec3& b : {b0, b1}) EXPECT_NEAR(std::hypot(b.x, b.z), r, 1e-6f);
    EXPECT_VEC3(cornerNormal(m, t, 0), h * b0.x / r / len, r / len, h * b0.z / r / len, 1e-6f);
    EXPECT_VEC3(cornerNormal(m, t, 2), h * b1.x / r / len, r / len, h * b1.z / r / len, 1e-6f);
    EXPECT_NEAR(glm::dot(cornerNormal(m, t, 0), apex - b0), 0.0f, 1e-6f);
    glm::vec2 bis = glm::normalize(glm::vec2(b0.x + b1.x, b0.z + b1.z));
    EXPECT_VEC3(cornerNormal(m, t, 1), h * bis.x / len, r / len, h * bis.y / len, 1e-6f);
  }
  // A side triangle's plane holds the apex and its chord, r' = r cos(pi/s) from the axis, so its
  // normal is (h cos phi_m, r', h sin phi_m) / len' at the middle angle; with a base vertex pi/s away
  // the dot is (h^2 cos(pi/s) + r r') / (len len') = cos(pi/s) len / len' >= cos(pi/s).
  expectWindingMatchesNormals(m, float(std::cos(kPi / 40)) - 1e-5f);
}

TEST(Cone, ClosedWithThePyramidVolume) {
  // The inscribed pyramid: V = (1/3) s/2 r^2 sin(2 pi/s) h exactly; against pi r^2 h / 3 the same
  // sin(x)/x bound as the cylinder. r = 1.5, h = 0.8, s = 30.
  const float r = 1.5f, h = 0.8f;
  const int s = 30;
  Mesh m = makeCone(r, h, s, false);
  EXPECT_EQ(closedProblem(m), "");
  double v = signedVolume(m), exact = polygonArea(r, s) * h / 3, analytic = kPi * r * r * h / 3, x = 2 * kPi / s;
  EXPECT_NEAR(v, exact, 1e-6 * exact);
  EXPECT_LE(v, analytic);
  EXPECT_GE(v, analytic * (1 - x * x / 6));
}

TEST(Cone, OpenHasOneBoundaryRing) {
  Mesh m = makeCone(1.0f, 1.0f, 12, true);
  EXPECT_EQ(openEdges(m), 12u);
}

// ---------------------------------------------------------------------------------------------
// Torus.

TEST(Torus, CountsAndAnalyticNormals) {
  // W wraps x S segments: W S vertices (and seam copies), 2 W S triangles. The normal at a vertex is the unit vector
  // from the tube's centre circle point (R cos u, R sin u, 0) to the vertex, i.e.
  // (p - R * normalize(p.x, p.y, 0)) / r.
  const float R = 1.2f, r = 0.4f;
  Mesh m = makeTorus(R, r, 48, 24);
  expectWellFormed(m);
  EXPECT_EQ(m.positions.size(), 49u * 25u);  // W S + the texture seams' copies: S + 1 at s = 1, W at t = 1
  EXPECT_EQ(m.triangleCount(), 2u * 48u * 24u);
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    SCOPED_TRACE("vertex " + std::to_string(i));
    const vec3& p = m.positions[i];
    vec3 centre = R * glm::normalize(vec3(p.x, p.y, 0.0f));
    vec3 expected = (p - centre) / r;
    EXPECT_VEC3(m.normals[i], expected.x, expected.y, expected.z, 2e-5f);
  }
  expectWindingMatchesNormals(m, 0.95f);
}

TEST(Torus, ClosedWithTheExactPolyhedralVolume) {
  // Each cell's four corners form an isosceles trapezoid (mirror-symmetric about the half-angle
  // plane), so the mesh is the polygon Q (the S-gon of radius r about (R, 0)) swept linearly between
  // consecutive half-planes u_i, u_i+1. That map's Jacobian is rho sin(2 pi / W), so each wedge has
  // volume sin(2 pi/W) * integral over Q of rho dA = sin(2 pi/W) R area(Q), and in all
  // V = W sin(2 pi/W) R S/2 r^2 sin(2 pi/S), which tends to 2 pi^2 R r^2 (Pappus).
  const float R = 1.2f, r = 0.4f;
  const int W = 48, S = 24;
  Mesh m = makeTorus(R, r, W, S);
  EXPECT_EQ(closedProblem(m), "");
  double v = signedVolume(m);
  double exact = W * std::sin(2 * kPi / W) * R * polygonArea(r, S);
  double analytic = 2 * kPi * kPi * R * r * r;
  EXPECT_NEAR(v, exact, 1e-6 * exact);
  EXPECT_LT(v, analytic);
  EXPECT_GT(v, 0.98 * analytic);  // sin(x)/x at x = 2pi/48 and 2pi/24: 0.99715 * 0.98862 = 0.98579
}

// ---------------------------------------------------------------------------------------------
// Spheres: closed and outward, with the volume of the inscribed polyhedron.

TEST(SphereVolume, BasePolyhedraByHand) {
  // Regular tetrahedron in the unit sphere: V = 8 / (9 sqrt3) = 0.513200.
  // Regular icosahedron in the unit sphere: edge a = 1 / sin(2 pi / 5) = 1.051462,
  // V = 5/12 (3 + sqrt5) a^3 = 2.536151.
  Mesh t = makeSphere(1.0f, 0, SphereBase::Tetrahedron, SphereNormals::Vertex);
  EXPECT_NEAR(signedVolume(t), 0.513200, 1e-5);
  Mesh i = makeSphere(1.0f, 0, SphereBase::Icosahedron, SphereNormals::Vertex);
  EXPECT_NEAR(signedVolume(i), 2.536151, 1e-5);
}

TEST(SphereVolume, BetweenTheInscribedAndTheCircumscribedBall) {
  // A convex polyhedron with its vertices on the sphere of radius r holds the ball of radius
  // r_in = the least distance from the centre to a face plane, and lies inside the ball of r:
  // 4/3 pi r_in^3 <= V <= 4/3 pi r^3. Both bases, in both normal modes (face mode is unwelded but
  // has the same triangles), up to n = 5.
  for (SphereBase base : {SphereBase::Tetrahedron, SphereBase::Icosahedron})
    for (SphereNormals normals : {SphereNormals::Vertex, SphereNormals::Face})
      for (int n = 1; n <= 5; ++n) {
        SCOPED_TRACE(std::string(base == SphereBase::Tetrahedron ? "tetrahedron" : "icosahedron") + " n=" + std::to_string(n) +
                     (normals == SphereNormals::Face ? " face" : " vertex"));
        const float radius = 1.7f;
        Mesh m = makeSphere(radius, n, base, normals);
        EXPECT_EQ(closedProblem(m), "");
        double rIn = radius;
        for (std::size_t t = 0; t < m.triangleCount(); ++t) {
          glm::dvec3 a(corner(m, t, 0)), b(corner(m, t, 1)), c(corner(m, t, 2));
          rIn = std::min(rIn, glm::dot(glm::normalize(glm::cross(b - a, c - a)), a));  // > 0: outward
        }
        ASSERT_GT(rIn, 0.0);
        double v = signedVolume(m);
        EXPECT_LE(v, 4.0 / 3.0 * kPi * radius * radius * radius * (1 + 1e-6));
        EXPECT_GE(v, 4.0 / 3.0 * kPi * rIn * rIn * rIn * (1 - 1e-6));
      }
}

}  // namespace
}  // namespace glint
