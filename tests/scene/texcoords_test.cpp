// Texture coordinates of the procedural shapes (docs/scene-format.md#texture-coordinates). The
// expected (s, t) are worked out in the comments from the documented parameterisation and the
// shapes' exact vertices, never printed by the code under test.
#include <glint/shapes.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace glint {
namespace {

using glm::vec2;
using glm::vec3;

constexpr double kPi = 3.14159265358979323846;
constexpr float kTol = 1e-5f;

// Every (s, t) a vertex at position p (and normal n, when given) carries, sorted.
std::vector<vec2> texcoordsAt(const Mesh& m, vec3 p, const vec3* n = nullptr, float tol = 1e-5f) {
  std::vector<vec2> out;
  for (std::size_t i = 0; i < m.positions.size(); ++i)
    if (glm::length(m.positions[i] - p) < tol && (!n || glm::length(m.normals[i] - *n) < tol)) out.push_back(m.texcoords[i]);
  std::sort(out.begin(), out.end(), [](vec2 a, vec2 b) { return a.x != b.x ? a.x < b.x : a.y < b.y; });
  return out;
}
vec2 only(const std::vector<vec2>& v) {
  EXPECT_EQ(v.size(), 1u);
  return v.empty() ? vec2(-9.0f) : v[0];
}
void expectSt(vec2 st, float s, float t, float tol = kTol) {
  EXPECT_NEAR(st.x, s, tol);
  EXPECT_NEAR(st.y, t, tol);
}
#define EXPECT_ST(v, ...)       \
  do {                          \
    SCOPED_TRACE(#v);           \
    expectSt((v), __VA_ARGS__); \
  } while (0)

vec2 cornerSt(const Mesh& m, std::size_t tri, int k) { return m.texcoords[m.indices[3 * tri + std::size_t(k)]]; }

// One per position, finite, in [0, 1] (s up to sMax where a seam cuts through a triangle).
void expectValid(const Mesh& m, float sMax = 1.0f) {
  ASSERT_TRUE(m.hasTexcoords());
  ASSERT_EQ(m.texcoords.size(), m.positions.size());
  ASSERT_EQ(m.normals.size(), m.positions.size());
  for (std::uint32_t i : m.indices) ASSERT_LT(i, m.positions.size());
  for (std::size_t i = 0; i < m.texcoords.size(); ++i) {
    const vec2 st = m.texcoords[i];
    ASSERT_TRUE(std::isfinite(st.x) && std::isfinite(st.y)) << i;
    ASSERT_GE(st.x, 0.0f) << i;
    ASSERT_LE(st.x, sMax) << i;
    ASSERT_GE(st.y, 0.0f) << i;
    ASSERT_LE(st.y, 1.0f) << i;
  }
}

// The largest difference of s (or t) between two corners of one triangle.
float spread(const Mesh& m, std::size_t tri, int axis) {
  float lo = 9.0f, hi = -9.0f;
  for (int k = 0; k < 3; ++k) lo = std::min(lo, cornerSt(m, tri, k)[axis]), hi = std::max(hi, cornerSt(m, tri, k)[axis]);
  return hi - lo;
}

// ---------------------------------------------------------------------------------------------
// Plane and cube.

TEST(Texcoords, PlaneIsTheUnitSquareFromTheMinusXMinusYCorner) {
  // makePlane({2, 4}, 2): vertex j * 3 + i at ((i / 2 - 1/2) * 2, (j / 2 - 1/2) * 4, 0), (s, t) = (i, j) / 2.
  Mesh m = makePlane({2.0f, 4.0f}, 2);
  expectValid(m);
  EXPECT_ST(only(texcoordsAt(m, {-1.0f, -2.0f, 0.0f})), 0.0f, 0.0f);
  EXPECT_ST(only(texcoordsAt(m, {1.0f, 2.0f, 0.0f})), 1.0f, 1.0f);
  EXPECT_ST(only(texcoordsAt(m, {1.0f, 0.0f, 0.0f})), 1.0f, 0.5f);
  EXPECT_ST(only(texcoordsAt(m, {0.0f, 2.0f, 0.0f})), 0.5f, 1.0f);
  EXPECT_EQ(m.positions.size(), 9u);  // no copies
}

TEST(Texcoords, CubeFacesAreUprightAndUnmirroredSeenFromOutside) {
  // Size (2, 4, 6): half sizes (1, 2, 3). Each face's (0, 0) corner and its (1, 1) corner:
  // +x: s along -z, t along +y: (1, -2, 3) -> (0, 0), (1, 2, -3) -> (1, 1)
  // -x: s along +z:             (-1, -2, -3) -> (0, 0), (-1, 2, 3) -> (1, 1)
  // +z: s along +x:             (-1, -2, 3) -> (0, 0), (1, 2, 3) -> (1, 1)
  // -z: s along -x:             (1, -2, -3) -> (0, 0), (-1, 2, -3) -> (1, 1)
  // +y: s along +x, t along -z: (-1, 2, 3) -> (0, 0), (1, 2, -3) -> (1, 1)
  // -y: s along +x, t along +z: (-1, -2, -3) -> (0, 0), (1, -2, 3) -> (1, 1)
  Mesh m = makeCube({2.0f, 4.0f, 6.0f});
  expectValid(m);
  struct Face {
    vec3 n, origin, far;
  } faces[] = {{{1, 0, 0}, {1, -2, 3}, {1, 2, -3}},   {{-1, 0, 0}, {-1, -2, -3}, {-1, 2, 3}},
               {{0, 0, 1}, {-1, -2, 3}, {1, 2, 3}},   {{0, 0, -1}, {1, -2, -3}, {-1, 2, -3}},
               {{0, 1, 0}, {-1, 2, 3}, {1, 2, -3}},   {{0, -1, 0}, {-1, -2, -3}, {1, -2, 3}}};
  for (const Face& f : faces) {
    SCOPED_TRACE("face normal " + std::to_string(f.n.x) + " " + std::to_string(f.n.y) + " " + std::to_string(f.n.z));
    EXPECT_ST(only(texcoordsAt(m, f.origin, &f.n)), 0.0f, 0.0f, 0.0f);
    EXPECT_ST(only(texcoordsAt(m, f.far, &f.n)), 1.0f, 1.0f, 0.0f);
  }
  // The +z face's corner (1, -2, 3) is at s = 1, t = 0.
  const vec3 z(0, 0, 1);
  EXPECT_ST(only(texcoordsAt(m, {1, -2, 3}, &z)), 1.0f, 0.0f, 0.0f);
  EXPECT_EQ(m.positions.size(), 24u);
}

// ---------------------------------------------------------------------------------------------
// Sphere.

// The documented parameterisation, written out here: s = angle from +x towards -z over 2 pi in
// [0, 1), t = 1/2 + latitude / pi.
double sOf(vec3 p) {
  double s = std::atan2(-double(p.z), double(p.x)) / (2.0 * kPi);
  return s < 0.0 ? s + 1.0 : s;
}
double tOf(vec3 p) { return 0.5 + std::asin(std::clamp(double(p.y) / glm::length(glm::dvec3(p)), -1.0, 1.0)) / kPi; }

TEST(Texcoords, IcosahedronVerticesByHand) {
  // phi = 1.618034; the vertices are normalize(...) of the icosahedron's (0, +-1, +-phi) family.
  // Vertex 0 (-1, phi, 0): s = atan2(0, -1) / 2pi = 1/2, t = 1/2 + atan(phi) / pi = 1/2 + 1.017222 / pi
  //   = 0.823792.
  // Vertex 11 (-phi, 0, 1): s = 1 - (pi - atan(1/phi)) / 2pi = 1 - 2.588019 / 2pi = 0.588104, t = 1/2.
  // Vertex 5 (0, 1, phi): s = 3/4, t = 1/2 + atan(1/phi) / pi = 1/2 + 0.553574 / pi = 0.676208.
  // The first triangle (0, 11, 5) spans s in [0.5, 0.75]: no seam.
  const float phi = 1.6180339887f;
  Mesh m = makeSphere(2.0f, 0, SphereBase::Icosahedron, SphereNormals::Vertex);
  expectValid(m, 1.5f);
  EXPECT_ST(cornerSt(m, 0, 0), 0.5f, 0.823792f);
  EXPECT_ST(cornerSt(m, 0, 1), 0.588104f, 0.5f);
  EXPECT_ST(cornerSt(m, 0, 2), 0.75f, 0.676208f);
  // Vertex 1 (1, phi, 0) lies on the seam (z = 0, x > 0): s = 0 towards -z (triangle (7, 1, 8),
  // s from 0 to 1/4) and a copy at s = 1 towards +z (triangle (1, 5, 9), s 3/4 and 0.911896).
  const vec3 v1 = 2.0f * glm::normalize(vec3(1.0f, phi, 0.0f));
  const std::vector<vec2> seam = texcoordsAt(m, v1);
  ASSERT_EQ(seam.size(), 2u);
  EXPECT_ST(seam[0], 0.0f, 0.823792f);
  EXPECT_ST(seam[1], 1.0f, 0.823792f);
  // Vertex 9 (phi, 0, 1): s = 1 - atan(1/phi) / 2pi = 1 - 0.088104 = 0.911896, t = 1/2, only.
  EXPECT_ST(only(texcoordsAt(m, 2.0f * glm::normalize(vec3(phi, 0.0f, 1.0f)))), 0.911896f, 0.5f);
  // The front, tetrahedron vertex 0 = (0, 0, 1): s = 3/4, t = 1/2.
  Mesh tet = makeSphere(1.0f, 0, SphereBase::Tetrahedron, SphereNormals::Vertex);
  EXPECT_ST(only(texcoordsAt(tet, {0.0f, 0.0f, 1.0f})), 0.75f, 0.5f);
}

TEST(Texcoords, SpherePoleTakesTheMeanOfItsTriangle) {
  // Icosahedron n = 1: the north pole (0, 1, 0) is the midpoint of vertices 0 and 1. In the child
  // triangle (v0, m01, m07) the other corners are v0 (s = 1/2) and m07 = normalize(-1, phi + 1,
  // -phi) (s = (pi - atan(phi)) / 2pi = 2.124371 / 2pi = 0.338104): the pole's s there is their
  // mean 0.419052, t = 1.
  const float phi = 1.6180339887f;
  Mesh m = makeSphere(1.0f, 1, SphereBase::Icosahedron, SphereNormals::Vertex);
  expectValid(m, 1.5f);
  const vec3 v0 = glm::normalize(vec3(-1.0f, phi, 0.0f)), m07 = glm::normalize(vec3(-1.0f, phi + 1.0f, -phi)), pole(0, 1, 0);
  int found = 0;
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    int hasV0 = -1, hasM = -1, hasPole = -1;
    for (int k = 0; k < 3; ++k) {
      const vec3 p = m.positions[m.indices[3 * t + std::size_t(k)]];
      if (glm::length(p - v0) < 1e-5f) hasV0 = k;
      if (glm::length(p - m07) < 1e-5f) hasM = k;
      if (glm::length(p - pole) < 1e-5f) hasPole = k;
    }
    if (hasV0 < 0 || hasM < 0 || hasPole < 0) continue;
    ++found;
    EXPECT_ST(cornerSt(m, t, hasPole), 0.419052f, 1.0f);
    EXPECT_ST(cornerSt(m, t, hasV0), 0.5f, 0.823792f);
    EXPECT_ST(cornerSt(m, t, hasM), 0.338104f, float(tOf(m07)));
  }
  EXPECT_EQ(found, 1);
}

TEST(Texcoords, SphereFollowsLongitudeAndLatitudeWithoutSeamTriangles) {
  for (SphereBase base : {SphereBase::Tetrahedron, SphereBase::Icosahedron})
    for (SphereNormals normals : {SphereNormals::Vertex, SphereNormals::Face}) {
      SCOPED_TRACE(std::string(base == SphereBase::Tetrahedron ? "tetrahedron" : "icosahedron") +
                   (normals == SphereNormals::Vertex ? " vertex" : " face"));
      const Mesh m = makeSphere(1.5f, 4, base, normals);
      expectValid(m, 1.5f);
      for (std::size_t tri = 0; tri < m.triangleCount(); ++tri) {
        bool touchesPole = false;
        glm::dvec2 q[3];
        for (int k = 0; k < 3; ++k) {
          const vec3 p = m.positions[m.indices[3 * tri + std::size_t(k)]];
          const vec2 st = cornerSt(m, tri, k);
          ASSERT_NEAR(st.y, tOf(p), 1e-5) << tri;
          q[k] = {p.x, p.z};
          if (p.x == 0.0f && p.z == 0.0f) {
            touchesPole = true;
            continue;
          }
          // s is the longitude, or the longitude + 1 across the seam.
          const double d = st.x - sOf(p);
          ASSERT_NEAR(d - std::round(d), 0.0, 1e-5) << tri;
        }
        // A triangle whose projection on the x-z plane contains the axis surrounds a pole: all of
        // s meets there. Any other lies within half a turn and must not wrap.
        auto side = [&](int a, int b) { return q[a].x * q[b].y - q[a].y * q[b].x; };
        const double e0 = side(0, 1), e1 = side(1, 2), e2 = side(2, 0);
        touchesPole = touchesPole || (e0 >= 0 && e1 >= 0 && e2 >= 0) || (e0 <= 0 && e1 <= 0 && e2 <= 0);
        if (!touchesPole) {
          ASSERT_LT(spread(m, tri, 0), 0.5f) << tri;
        }
      }
    }
}

TEST(Texcoords, SphereSeamCopiesKeepPositionAndNormalAndTheFirstVerticesKeepTheirNumbers) {
  // The welded sphere's vertices are the same as before (2 * 4^n + 2 distinct positions first, in the
  // same order); the copies after them repeat one of those positions with its normal.
  const Mesh m = makeSphere(1.0f, 3, SphereBase::Tetrahedron, SphereNormals::Vertex);
  const std::size_t welded = 2 * 64 + 2;
  ASSERT_GT(m.positions.size(), welded);
  std::set<std::array<float, 3>> first;
  for (std::size_t i = 0; i < welded; ++i) first.insert({m.positions[i].x, m.positions[i].y, m.positions[i].z});
  EXPECT_EQ(first.size(), welded);
  for (std::size_t i = welded; i < m.positions.size(); ++i) {
    std::size_t original = welded;
    for (std::size_t j = 0; j < welded; ++j)
      if (m.positions[j] == m.positions[i]) original = j;
    ASSERT_LT(original, welded) << i;
    EXPECT_EQ(m.normals[i], m.normals[original]);
    EXPECT_NE(m.texcoords[i], m.texcoords[original]);
  }
}

TEST(Texcoords, TessellatedSphereIsIndependentOfTheCentre) {
  Sphere s;
  s.radius = 2.0f;
  s.subdivisions = 2;
  s.center = {3.0f, -1.0f, 5.0f};
  const Mesh moved = tessellate(s);
  s.center = vec3(0.0f);
  const Mesh still = tessellate(s);
  EXPECT_EQ(moved.texcoords, still.texcoords);
  // Averaged normals keep the seam: each vertex the smoothing makes carries the texcoords of the
  // corner it came from.
  s.normals = ShapeNormals::Averaged;
  const Mesh smooth = tessellate(s);
  ASSERT_EQ(smooth.triangleCount(), still.triangleCount());
  for (std::size_t c = 0; c < still.indices.size(); ++c) ASSERT_EQ(smooth.texcoords[smooth.indices[c]], still.texcoords[still.indices[c]]) << c;
}

TEST(Texcoords, FaceNormalsKeepEachCornersTexcoords) {
  // withFaceNormals unshares every corner; each keeps the (s, t) it had.
  const Mesh torus = makeTorus(2.0f, 0.5f, 6, 5);
  const Mesh faceted = withFaceNormals(torus);
  ASSERT_TRUE(faceted.hasTexcoords());
  ASSERT_EQ(faceted.indices.size(), torus.indices.size());
  for (std::size_t c = 0; c < torus.indices.size(); ++c)
    ASSERT_EQ(faceted.texcoords[faceted.indices[c]], torus.texcoords[torus.indices[c]]) << c;
}

// ---------------------------------------------------------------------------------------------
// Cylinder and cone.

TEST(Texcoords, CylinderByHand) {
  // r = 1, h = 2, 4 segments. Side column i at phi = i * 90 deg (from +x towards +z): s = 1 - i / 4,
  // t = 0 at y = -1 and 1 at y = 1; column 0 (1, y, 0) also as a copy at s = 0, which the last
  // quad uses. The front (0, y, 1) is s = 3/4. The top cap (+y): s = 1/2 + x / 2, t = 1/2 - z / 2;
  // the bottom cap (-y): t = 1/2 + z / 2.
  Mesh m = makeCylinder(1.0f, 2.0f, 4, false);
  expectValid(m);
  const vec3 ex(1, 0, 0), ez(0, 0, 1), up(0, 1, 0), down(0, -1, 0);
  const std::vector<vec2> seam = texcoordsAt(m, {1, -1, 0}, &ex);
  ASSERT_EQ(seam.size(), 2u);
  EXPECT_ST(seam[0], 0.0f, 0.0f);
  EXPECT_ST(seam[1], 1.0f, 0.0f);
  EXPECT_EQ(texcoordsAt(m, {1, 1, 0}, &ex).size(), 2u);
  EXPECT_ST(only(texcoordsAt(m, {0, 1, 1}, &ez)), 0.75f, 1.0f);
  EXPECT_ST(only(texcoordsAt(m, {0, 1, 0}, &up)), 0.5f, 0.5f);
  EXPECT_ST(only(texcoordsAt(m, {0, 1, 1}, &up)), 0.5f, 0.0f);
  EXPECT_ST(only(texcoordsAt(m, {1, 1, 0}, &up)), 1.0f, 0.5f);
  EXPECT_ST(only(texcoordsAt(m, {0, -1, 1}, &down)), 0.5f, 1.0f);
  EXPECT_ST(only(texcoordsAt(m, {0, -1, -1}, &down)), 0.5f, 0.0f);
  // The first quad's triangle (b0, t0, t1): s 1, 1, 3/4; the last quad's (b3, t3, t0'): 1/4, 1/4, 0.
  EXPECT_ST(cornerSt(m, 0, 0), 1.0f, 0.0f);
  EXPECT_ST(cornerSt(m, 0, 1), 1.0f, 1.0f);
  EXPECT_ST(cornerSt(m, 0, 2), 0.75f, 1.0f);
  EXPECT_ST(cornerSt(m, 6, 0), 0.25f, 0.0f);
  EXPECT_ST(cornerSt(m, 6, 2), 0.0f, 1.0f);
  EXPECT_ST(cornerSt(m, 7, 2), 0.0f, 0.0f);
  for (int segments : {3, 5, 16}) {
    for (bool open : {false, true}) {
      const Mesh c = makeCylinder(0.5f, 3.0f, segments, open);
      expectValid(c);
      for (std::size_t t = 0; t < 2 * std::size_t(segments); ++t) ASSERT_NEAR(spread(c, t, 0), 1.0f / float(segments), 1e-6f) << t;
    }
  }
}

TEST(Texcoords, ConeByHand) {
  // r = 1, h = 2, 4 segments: side triangle i = (ring i, apex i, ring i + 1) has s = (1 - i / 4,
  // 1 - (i + 1/2) / 4, 1 - (i + 1) / 4) and t = (0, 1, 0); the last ends on a copy of ring 0 at s = 0.
  // The base (-y) is planar like the cylinder's bottom cap.
  Mesh m = makeCone(1.0f, 2.0f, 4, false);
  expectValid(m);
  EXPECT_ST(cornerSt(m, 0, 0), 1.0f, 0.0f);
  EXPECT_ST(cornerSt(m, 0, 1), 0.875f, 1.0f);
  EXPECT_ST(cornerSt(m, 0, 2), 0.75f, 0.0f);
  EXPECT_ST(cornerSt(m, 3, 0), 0.25f, 0.0f);
  EXPECT_ST(cornerSt(m, 3, 1), 0.125f, 1.0f);
  EXPECT_ST(cornerSt(m, 3, 2), 0.0f, 0.0f);
  EXPECT_EQ(m.positions[m.indices[11]], m.positions[0]);
  const vec3 down(0, -1, 0);
  EXPECT_ST(only(texcoordsAt(m, {0, -1, 1}, &down)), 0.5f, 1.0f);
  EXPECT_ST(only(texcoordsAt(m, {-1, -1, 0}, &down)), 0.0f, 0.5f);
}

// ---------------------------------------------------------------------------------------------
// Torus and teapot.

TEST(Torus, TexcoordsAroundBothCircles) {
  // R = 2, r = 1/2, 4 x 4: vertex (i, j) at u = i * 90 deg around z, v = j * 90 deg around the tube,
  // (s, t) = (i / 4, j / 4); the seams s = 1 (i = 4) and t = 1 (j = 4) are copies of i = 0, j = 0.
  // (R + r, 0, 0) is (i, j) = (0, 0): (0, 0), (1, 0), (0, 1), (1, 1).
  Mesh m = makeTorus(2.0f, 0.5f, 4, 4);
  expectValid(m);
  const std::vector<vec2> corner = texcoordsAt(m, {2.5f, 0.0f, 0.0f});
  ASSERT_EQ(corner.size(), 4u);
  EXPECT_ST(corner[0], 0.0f, 0.0f);
  EXPECT_ST(corner[1], 0.0f, 1.0f);
  EXPECT_ST(corner[2], 1.0f, 0.0f);
  EXPECT_ST(corner[3], 1.0f, 1.0f);
  const std::vector<vec2> outer = texcoordsAt(m, {0.0f, 2.5f, 0.0f});  // (1, 0) and its copy at t = 1
  ASSERT_EQ(outer.size(), 2u);
  EXPECT_ST(outer[0], 0.25f, 0.0f);
  EXPECT_ST(outer[1], 0.25f, 1.0f);
  EXPECT_ST(only(texcoordsAt(m, {-1.5f, 0.0f, 0.0f})), 0.5f, 0.5f);    // (2, 2): the inner equator
  EXPECT_ST(only(texcoordsAt(m, {0.0f, -2.0f, -0.5f})), 0.75f, 0.75f); // (3, 3): the bottom
  const std::vector<vec2> top = texcoordsAt(m, {2.0f, 0.0f, 0.5f});    // (0, 1) and its copy at s = 1
  ASSERT_EQ(top.size(), 2u);
  EXPECT_ST(top[0], 0.0f, 0.25f);
  EXPECT_ST(top[1], 1.0f, 0.25f);
  // W S vertices plus the copies: S + 1 at s = 1 and W at t = 1.
  EXPECT_EQ(makeTorus(1.2f, 0.4f, 48, 24).positions.size(), 49u * 25u);
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    ASSERT_NEAR(spread(m, t, 0), 0.25f, 1e-6f);
    ASSERT_NEAR(spread(m, t, 1), 0.25f, 1e-6f);
  }
}

}  // namespace
}  // namespace glint
