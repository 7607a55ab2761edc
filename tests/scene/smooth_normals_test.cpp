// Tests of smoothNormals: angle-weighted averaging (Thurmer & Wuthrich 1998) across smooth edges,
// creases, splitting and welding of vertices, dropped zero-area triangles and the fall-backs.
// The expected vectors are computed by hand in the comments.
#include <glint/shapes.h>

#include <gtest/gtest.h>

#include <array>

#include <cmath>
#include <set>
#include <string>

#include "scene/mesh_checks.h"

namespace glint {
namespace {

using glm::vec3;

constexpr float kTol = 1e-5f;

using testing::corner;
using testing::cornerNormal;
using testing::expectVec3;

// A triangle soup: each triangle its own three vertices (as a loader with face normals makes it).
Mesh soup(std::initializer_list<std::array<vec3, 3>> triangles) {
  Mesh m;
  for (const auto& t : triangles)
    for (const vec3& p : t) {
      m.indices.push_back(std::uint32_t(m.positions.size()));
      m.positions.push_back(p);
      m.normals.push_back(vec3(0.0f, 0.0f, 1.0f));
    }
  return m;
}

// The normal smoothNormals gave the corner of `m` at position p (the first such corner).
vec3 normalAt(const Mesh& m, const vec3& p) {
  for (std::size_t i = 0; i < m.positions.size(); ++i)
    if (m.positions[i] == p) return m.normals[i];
  ADD_FAILURE() << "no vertex at (" << p.x << ", " << p.y << ", " << p.z << ")";
  return vec3(0.0f);
}

// Three right-angled triangles around the origin, one in each coordinate plane, of areas 1/2, 1 and 3:
//   T1 = (0,0,0), (1,0,0), (0,1,0): cross = (0,0,1), angle at the origin 90 deg, area 1/2;
//   T2 = (0,0,0), (0,1,0), (0,0,2): cross = (2,0,0), 90 deg, area 1;
//   T3 = (0,0,0), (0,0,2), (3,0,0): cross = (0,6,0), 90 deg, area 3.
// T1-T2 share the edge to (0,1,0) and T2-T3 the edge to (0,0,2), each traversed both ways.
Mesh octantFan() {
  return soup({{vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0)},
               {vec3(0, 0, 0), vec3(0, 1, 0), vec3(0, 0, 2)},
               {vec3(0, 0, 0), vec3(0, 0, 2), vec3(3, 0, 0)}});
}

TEST(SmoothNormals, AngleWeightingOnAHandBuiltFan) {
  // With a crease of 120 deg (the faces meet at 90) all three join at the origin. Angle weights:
  // (pi/2) (z + x + y) -> (1, 1, 1) / sqrt3 = 0.577350 each, whatever the triangles' sizes.
  // At (0,1,0): T1's angle between (0,-1,0) and (1,-1,0) is pi/4; T2's between (0,-1,0) and (0,-1,2)
  // is atan2(2, 1) = 1.107149; the normal (1.107149, 0, 0.785398) / 1.357435 = (0.815618, 0, 0.578590).
  // At (0,0,2): T2's angle between (0,0,-2) and (0,1,-2) is atan2(1, 2) = 0.463648, T3's between
  // (0,0,-2) and (3,0,-2) is atan2(3, 2) = 0.982794: (0.463648, 0.982794, 0) / 1.086670 =
  // (0.426668, 0.904408, 0). The far corners keep their one face: (1,0,0) -> z, (3,0,0) -> y.
  Mesh m = smoothNormals(octantFan(), 120.0f);
  EXPECT_EQ(m.triangleCount(), 3u);
  EXPECT_EQ(m.positions.size(), 5u);  // one vertex per position: a single group at each
  EXPECT_VEC3(normalAt(m, vec3(0, 0, 0)), 0.577350f, 0.577350f, 0.577350f);
  EXPECT_VEC3(normalAt(m, vec3(0, 1, 0)), 0.815618f, 0.0f, 0.578590f);
  EXPECT_VEC3(normalAt(m, vec3(0, 0, 2)), 0.426668f, 0.904408f, 0.0f);
  EXPECT_VEC3(normalAt(m, vec3(1, 0, 0)), 0.0f, 0.0f, 1.0f);
  EXPECT_VEC3(normalAt(m, vec3(3, 0, 0)), 0.0f, 1.0f, 0.0f);
}

TEST(SmoothNormals, AngleWeightingDiffersFromAreaWeighting) {
  // The same fan, area weighted (averageNormals): at the origin 1/2 z + 1 x + 3 y, i.e.
  // (1, 3, 0.5) / sqrt(10.25) = (0.312348, 0.937043, 0.156174): pulled towards the big triangle,
  // where the angle weights give the symmetric (1, 1, 1) / sqrt3.
  Mesh area = octantFan();
  averageNormals(area);
  EXPECT_VEC3(area.normals[0], 0.312348f, 0.937043f, 0.156174f);
  Mesh angle = smoothNormals(octantFan(), 120.0f);
  EXPECT_GT(glm::length(normalAt(angle, vec3(0, 0, 0)) - area.normals[0]), 0.3f);
}

TEST(SmoothNormals, CreaseBelowTheFaceAngleKeepsFaceNormals) {
  // At 60 deg every edge of the fan (90 deg between normals) is sharp: 9 vertices, face normals.
  Mesh m = smoothNormals(octantFan(), 60.0f);
  EXPECT_EQ(m.positions.size(), 9u);
  const vec3 faces[3] = {vec3(0, 0, 1), vec3(1, 0, 0), vec3(0, 1, 0)};
  for (std::size_t t = 0; t < 3; ++t)
    for (int k = 0; k < 3; ++k) EXPECT_VEC3(cornerNormal(m, t, k), faces[t].x, faces[t].y, faces[t].z);
}

TEST(SmoothNormals, CubeWithThirtyDegreesStaysACube) {
  // Within a face the two triangles are coplanar (0 deg): joined. Across the cube's edges 90 deg:
  // sharp. Every corner keeps its face's axis normal; 6 faces x 4 = 24 vertices, corners unchanged.
  Mesh cube = makeCube(vec3(2.0f));
  Mesh m = smoothNormals(cube, 30.0f);
  ASSERT_EQ(m.triangleCount(), 12u);
  EXPECT_EQ(m.positions.size(), 24u);
  EXPECT_EQ(m.droppedTriangles, 0u);
  for (std::size_t t = 0; t < 12; ++t)
    for (int k = 0; k < 3; ++k) {
      SCOPED_TRACE("triangle " + std::to_string(t) + " corner " + std::to_string(k));
      EXPECT_EQ(corner(m, t, k), corner(cube, t, k));
      EXPECT_EQ(cornerNormal(m, t, k), cornerNormal(cube, t, k));
    }
}

TEST(SmoothNormals, CubeAboveNinetyDegreesIsRoundedAtTheCorners) {
  // At 120 deg all edges are smooth. At a corner each of the three faces contributes a total angle
  // of 90 deg (its square's corner, whether one triangle holds it or two share it), so the normal is
  // (+-1, +-1, +-1) / sqrt3 = p / |p| for the size-2 cube; one normal per corner, but a corner's three faces keep
  // their own texture coordinates where they differ: by the faces' rules (texcoords_test.cpp) two
  // of them agree at the four corners (+,+,-), (+,-,-), (-,+,-), (-,-,-) (e.g. -x and -y both (0, 0)
  // at (-1,-1,-1)), so 4 * 3 + 4 * 2 = 20 vertices.
  Mesh m = smoothNormals(makeCube(vec3(2.0f)), 120.0f);
  EXPECT_EQ(m.positions.size(), 20u);
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    vec3 expected = m.positions[i] / std::sqrt(3.0f);
    EXPECT_VEC3(m.normals[i], expected.x, expected.y, expected.z);
  }
}

TEST(SmoothNormals, AnEdgeExactlyAtTheCreaseAngleIsSmooth) {
  // Sharp means "above the crease": the cube's 90 degree edges are smooth at a crease of 90 (8
  // vertices' worth of normals, on 20 vertices for the texture coordinates, though cos(90 deg)
  // rounds to 6e-17 > 0 = the normals' dot) and sharp at 89.9 (24).
  EXPECT_EQ(smoothNormals(makeCube(vec3(2.0f)), 90.0f).positions.size(), 20u);
  EXPECT_EQ(smoothNormals(makeCube(vec3(2.0f)), 89.9f).positions.size(), 24u);
  // And at 0 only coplanar neighbours join: the cube's face diagonals.
  EXPECT_EQ(smoothNormals(makeCube(vec3(2.0f)), 0.0f).positions.size(), 24u);
}

TEST(SmoothNormals, SphereWithSixtyDegreesIsSmooth) {
  // An icosphere n = 3 (642 positions, neighbouring faces a few degrees apart): one smoothing group
  // per position, so 642 positions, on as many vertices as the welded sphere has with its texture
  // seam's copies, and normals within a fraction of a degree of p / r.
  const float r = 2.0f;
  Mesh sphere = makeSphere(r, 3, SphereBase::Icosahedron, SphereNormals::Face);  // unshared input
  ASSERT_EQ(sphere.positions.size(), 3u * 1280u);
  Mesh m = smoothNormals(sphere, 60.0f);
  std::set<std::array<float, 3>> positions;
  for (const vec3& p : m.positions) positions.insert({p.x, p.y, p.z});
  EXPECT_EQ(positions.size(), 642u);
  EXPECT_EQ(m.positions.size(), makeSphere(r, 3, SphereBase::Icosahedron, SphereNormals::Vertex).positions.size());
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    EXPECT_NEAR(glm::length(m.normals[i]), 1.0f, kTol);
    EXPECT_GT(glm::dot(m.normals[i], m.positions[i] / r), 0.9999f) << "vertex " << i;
  }
}

TEST(SmoothNormals, TetrahedronWithSixtyDegreesStaysFaceted) {
  // The regular tetrahedron's face normals are acos(-1/3) = 109.47 deg apart: every edge is sharp.
  Mesh m = smoothNormals(makeSphere(1.0f, 0, SphereBase::Tetrahedron, SphereNormals::Vertex), 60.0f);
  EXPECT_EQ(m.positions.size(), 12u);
  for (std::size_t t = 0; t < 4; ++t) {
    vec3 f = faceNormal(corner(m, t, 0), corner(m, t, 1), corner(m, t, 2));
    for (int k = 0; k < 3; ++k) EXPECT_VEC3(cornerNormal(m, t, k), f.x, f.y, f.z);
  }
}

TEST(SmoothNormals, CylinderSidesBecomeRadialAndCapsStayFlat) {
  // At a side vertex the two adjacent quads each contribute 90 deg of corner angle with face normals
  // at +-pi/s about the vertex's azimuth: the sum is exactly radial, (x, 0, z) / r. The side-cap
  // edges are 90 deg: sharp at 60, so the caps keep (0, +-1, 0). 4 s + 4 vertices, as built (with
  // the texture seam's 2 copies).
  const float r = 1.3f;
  const int s = 16;
  Mesh m = smoothNormals(makeCylinder(r, 2.0f, s, false), 60.0f);
  EXPECT_EQ(m.positions.size(), std::size_t(4 * s + 4));
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    bool cap = std::fabs(faceNormal(corner(m, t, 0), corner(m, t, 1), corner(m, t, 2)).y) > 0.5f;
    for (int k = 0; k < 3; ++k) {
      vec3 p = corner(m, t, k), n = cornerNormal(m, t, k);
      if (cap) EXPECT_VEC3(n, 0.0f, p.y > 0 ? 1.0f : -1.0f, 0.0f);
      else EXPECT_VEC3(n, p.x / r, 0.0f, p.z / r, 1e-6f);
    }
  }
}

TEST(SmoothNormals, ZeroAreaTrianglesAreDroppedAndCounted) {
  // One good triangle; one with collinear corners; one with two coincident corners (distinct
  // vertices); one with a repeated index. The mesh already counted 3 dropped: 3 + 3 = 6.
  Mesh m = soup({{vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0)},
                 {vec3(0, 0, 0), vec3(1, 1, 1), vec3(2, 2, 2)},
                 {vec3(5, 5, 5), vec3(5, 5, 5), vec3(6, 5, 5)}});
  m.indices.insert(m.indices.end(), {0, 0, 1});
  m.droppedTriangles = 3;
  Mesh out = smoothNormals(m, 60.0f);
  EXPECT_EQ(out.triangleCount(), 1u);
  EXPECT_EQ(out.droppedTriangles, 6u);
  EXPECT_EQ(out.positions.size(), 3u);  // only what the kept triangle uses
  for (const vec3& n : out.normals) EXPECT_VEC3(n, 0.0f, 0.0f, 1.0f);
}

TEST(SmoothNormals, CancellingNormalsFallBackToTheFaceNormal) {
  // A triangle and its reverse back to back: all three edges are traversed both ways and at
  // crease 180 (cos = -1) they are smooth, but +z and -z cancel. Each corner takes its own face's
  // normal instead of a zero or made-up one: 3 vertices with +z, 3 with -z.
  Mesh m = soup({{vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0)}, {vec3(1, 0, 0), vec3(0, 0, 0), vec3(0, 1, 0)}});
  Mesh out = smoothNormals(m, 180.0f);
  EXPECT_EQ(out.positions.size(), 6u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_VEC3(cornerNormal(out, 0, k), 0.0f, 0.0f, 1.0f);
    EXPECT_VEC3(cornerNormal(out, 1, k), 0.0f, 0.0f, -1.0f);
  }
}

TEST(SmoothNormals, NonManifoldEdgesAreSharp) {
  // T1 = A, B, (0.5, 1, 0): normal +z. T2 = B, A, (0.5, -1, -0.5): cross((-1,0,0), (-0.5,-1,-0.5)) =
  // (0, -0.5, 1) -> (0, -0.447214, 0.894427), 26.6 deg from T1. Alone they join along A-B: A and B
  // weld, 4 vertices. A third triangle T3 = B, A, (0.5, 0, 1) (normal +y) on the same edge makes it
  // non-manifold, hence sharp even at 180: 9 vertices, each corner its face's normal.
  const vec3 a(0, 0, 0), b(1, 0, 0);
  Mesh two = soup({{a, b, vec3(0.5f, 1, 0)}, {b, a, vec3(0.5f, -1, -0.5f)}});
  EXPECT_EQ(smoothNormals(two, 180.0f).positions.size(), 4u);
  Mesh three = soup({{a, b, vec3(0.5f, 1, 0)}, {b, a, vec3(0.5f, -1, -0.5f)}, {b, a, vec3(0.5f, 0, 1)}});
  Mesh out = smoothNormals(three, 180.0f);
  EXPECT_EQ(out.positions.size(), 9u);
  const vec3 faces[3] = {vec3(0, 0, 1), vec3(0, -0.447214f, 0.894427f), vec3(0, 1, 0)};
  for (std::size_t t = 0; t < 3; ++t)
    for (int k = 0; k < 3; ++k) EXPECT_VEC3(cornerNormal(out, t, k), faces[t].x, faces[t].y, faces[t].z);
}

TEST(SmoothNormals, InconsistentWindingIsSharp) {
  // A = (0,0,0), (1,0,0), (0,1,0) (+z) and B = (0,1,0), (0,0,0), (-1,0,0): cross((0,-1,0), (-1,-1,0))
  // = (0,0,-1). Both traverse (0,1,0) -> (0,0,0): a flipped neighbour, so the edge stays sharp (its
  // normal must not cancel A's): 6 vertices. B the right way round, (0,0,0), (0,1,0), (-1,0,0), is
  // +z and coplanar: the shared edge welds, 4 vertices, all +z.
  Mesh flipped = soup({{vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0)}, {vec3(0, 1, 0), vec3(0, 0, 0), vec3(-1, 0, 0)}});
  Mesh out = smoothNormals(flipped, 180.0f);
  EXPECT_EQ(out.positions.size(), 6u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_VEC3(cornerNormal(out, 0, k), 0.0f, 0.0f, 1.0f);
    EXPECT_VEC3(cornerNormal(out, 1, k), 0.0f, 0.0f, -1.0f);
  }
  Mesh good = soup({{vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0)}, {vec3(0, 0, 0), vec3(0, 1, 0), vec3(-1, 0, 0)}});
  Mesh welded = smoothNormals(good, 180.0f);
  EXPECT_EQ(welded.positions.size(), 4u);
  for (const vec3& n : welded.normals) EXPECT_VEC3(n, 0.0f, 0.0f, 1.0f);
}

TEST(SmoothNormals, MaterialsSplitVerticesButNotTheSmoothing) {
  // The hinge of the previous tests with T1 in material 0 and T2 in material 1: the normals are
  // averaged across the material boundary (A and B get the same normal in both), but no vertex is
  // shared between materials: 6 vertices, vertexMaterial 0,0,0,1,1,1, materials kept.
  // At A: T1 (+z) with angle 63.43 deg (between (1,0,0) and (0.5,1,0): atan2(1, 0.5) = 1.107149),
  // T2 (0, -0.447214, 0.894427) with the angle between (1,0,0) and (0.5,-1,-0.5): cos = 0.5/sqrt1.5
  // = 0.408248, 1.150262 rad. Sum: (0, -0.514413, 1.107149 + 1.028825) = (0, -0.514413, 2.135974),
  // length 2.197045: (0, -0.234138, 0.972203).
  const vec3 a(0, 0, 0), b(1, 0, 0);
  Mesh m = soup({{a, b, vec3(0.5f, 1, 0)}, {b, a, vec3(0.5f, -1, -0.5f)}});
  m.materials.resize(2);
  m.materials[1].diffuse = glm::vec4(1, 0, 0, 1);
  m.materialNames = {"white", "red"};
  m.vertexMaterial = {0, 0, 0, 1, 1, 1};
  Mesh out = smoothNormals(m, 180.0f);
  ASSERT_TRUE(out.hasMaterials());
  EXPECT_EQ(out.positions.size(), 6u);
  EXPECT_EQ(out.materialNames, m.materialNames);
  EXPECT_EQ(out.materials[1].diffuse, glm::vec4(1, 0, 0, 1));
  for (std::size_t t = 0; t < 2; ++t)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(out.vertexMaterial[out.indices[3 * t + std::size_t(k)]], t);
  EXPECT_VEC3(cornerNormal(out, 0, 0), 0.0f, -0.234138f, 0.972203f);  // A in T1
  EXPECT_VEC3(cornerNormal(out, 1, 1), 0.0f, -0.234138f, 0.972203f);  // A in T2
}

TEST(SmoothNormals, TeapotSmoothsAcrossItsSeams) {
  // The teapot's patches meet bit for bit, so averaging welds the seams: fewer vertices than the
  // per-patch grids, the triangles and the dropped count unchanged, and every normal a unit vector
  // close to the exact derivative normal except along the rim's crease.
  Mesh exact = makeTeapot(8);
  Mesh m = smoothNormals(exact, 60.0f);
  EXPECT_EQ(m.triangleCount(), exact.triangleCount());
  EXPECT_EQ(m.droppedTriangles, exact.droppedTriangles);
  EXPECT_LT(m.positions.size(), exact.positions.size());
  std::size_t far = 0;
  for (std::size_t t = 0; t < m.triangleCount(); ++t)
    for (int k = 0; k < 3; ++k) {
      vec3 n = cornerNormal(m, t, k);
      ASSERT_NEAR(glm::length(n), 1.0f, kTol);
      ASSERT_EQ(corner(m, t, k), corner(exact, t, k));
      if (glm::dot(n, cornerNormal(exact, t, k)) < 0.99f) ++far;
    }
  EXPECT_LT(far, m.indices.size() / 20);
}

}  // namespace
}  // namespace glint
