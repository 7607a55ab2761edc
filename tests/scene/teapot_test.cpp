// Tests of the Utah teapot: counts from the patch structure, the extents of the published control
// points, seams without cracks, and normals that are unit, outward, tangent-perpendicular and
// well defined at the two poles. Expected values are derived from the published data in the
// comments (z up in the data; the mesh is y up: data (x, y, z) is mesh (x, z, -y)).
#include <glint/shapes.h>

#include <gtest/gtest.h>

#include "scene/mesh_checks.h"

#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace glint {
namespace {

using glm::vec3;

// Patches (zero-based) whose first row collapses to a pole: the lid knob 20-23 (point 204,
// (0, 0, 3.15) in the data) and the bottom 28-31 (point 270, the origin).
bool isPolePatch(int p) { return (p >= 20 && p <= 23) || p >= 28; }

// (patch, row i, column j) of every vertex, replaying the documented layout: patch by patch, the
// (N + 1)^2 grid v-major, less the unused vertex (0, N) of a pole patch.
struct GridVertex {
  int patch, i, j;
};
std::vector<GridVertex> layout(int level) {
  std::vector<GridVertex> out;
  for (int p = 0; p < 32; ++p)
    for (int i = 0; i <= level; ++i)
      for (int j = 0; j <= level; ++j)
        if (!(isPolePatch(p) && i == 0 && j == level)) out.push_back({p, i, j});
  return out;
}

// Index of grid vertex (p, i, j) in the layout above.
std::size_t indexOf(int level, int p, int i, int j) {
  std::size_t n = std::size_t(level) + 1, base = 0;
  for (int q = 0; q < p; ++q) base += n * n - (isPolePatch(q) ? 1 : 0);
  std::size_t k = std::size_t(i) * n + std::size_t(j);
  return base + k - (isPolePatch(p) && i > 0 ? 1 : 0);
}

TEST(Teapot, TrianglesAreThirtyTwoPatchesOfTwoNSquaredLessThePoles) {
  // 32 patches x N^2 cells x 2 triangles = 64 N^2. Each of the 8 pole patches has N cells on its
  // pole row whose first triangle has two corners on the pole: 8N zero-area triangles dropped.
  // Vertices: 32 (N + 1)^2, less one unused per pole patch.
  for (int n : {2, 3, 7, 10}) {
    SCOPED_TRACE("level " + std::to_string(n));
    Mesh m = makeTeapot(n);
    const std::size_t nn = std::size_t(n);
    EXPECT_EQ(teapotTriangles(n), 64 * nn * nn);
    EXPECT_EQ(m.triangleCount() + m.droppedTriangles, 64 * nn * nn);
    EXPECT_EQ(m.droppedTriangles, 8 * nn);
    EXPECT_EQ(m.positions.size(), 32 * (nn + 1) * (nn + 1) - 8);
    EXPECT_EQ(m.positions.size(), layout(n).size());
    ASSERT_EQ(m.normals.size(), m.positions.size());
    for (std::uint32_t i : m.indices) ASSERT_LT(i, m.positions.size());
    // No zero-area triangle is left.
    for (std::size_t t = 0; t < m.triangleCount(); ++t)
      ASSERT_NE(faceNormal(m.positions[m.indices[3 * t]], m.positions[m.indices[3 * t + 1]], m.positions[m.indices[3 * t + 2]]),
                vec3(0.0f))
          << "triangle " << t;
  }
  // Level 1: each patch is two triangles on its four corners. The spout tip's patches 18 and 19
  // have collinear corners (points 174, 177, 194, 197 all at y = 0, z = 2.4), so they lose both
  // triangles too: 8 + 4 = 12 dropped.
  Mesh one = makeTeapot(1);
  EXPECT_EQ(one.triangleCount() + one.droppedTriangles, 64u);
  EXPECT_EQ(one.droppedTriangles, 12u);
  EXPECT_EQ(teapotTriangles(kMaxTeapotLevel), 4194304u);
}

TEST(Teapot, BoundingBoxIsThePublishedExtentYUp) {
  // The control points span x [-3, 3.525], y [-2, 2], z [0, 3.15] (data, z up). A Bezier patch
  // interpolates its corners and lies in their convex hull; the extremes x = -3 (handle, point 136),
  // y = +-2 (body) and z = 0, 3.15 (the poles) are corner points, so the mesh reaches them exactly.
  // The spout's far edge (x max) is an interior point of the curve 177-197: 3.434075 at v = 0.41,
  // which level 10 samples at v = 0.4.
  // Y up: x [-3, 3.434], y [0, 3.15], z [-2, 2].
  Mesh m = makeTeapot(10);
  vec3 lo(1e9f), hi(-1e9f);
  for (const vec3& p : m.positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  EXPECT_EQ(lo.x, -3.0f);
  EXPECT_EQ(lo.y, 0.0f);
  EXPECT_EQ(lo.z, -2.0f);
  EXPECT_EQ(hi.y, 3.15f);
  EXPECT_EQ(hi.z, 2.0f);
  EXPECT_LE(hi.x, 3.434076f);
  EXPECT_GE(hi.x, 3.4339f);
  EXPECT_LT(hi.x, 3.525f);
}

TEST(Teapot, SeamsWeldExactlyAndOrientationIsConsistent) {
  // Neighbouring patches share their boundary curves, so every interior edge is traversed once in
  // each direction (by exact position), including the seam between the body's bottom and the
  // bottom patches, which are parametrized the other way round. What stays open (N edges each):
  // the rim's inner edge (4 patches), the lid's outer edge (4), the spout's tip (2) and base (2),
  // and the handle's two ends (2 + 2): 16 N.
  for (int n : {2, 5, 12}) {
    SCOPED_TRACE("level " + std::to_string(n));
    Mesh m = makeTeapot(n);
    auto edges = testing::directedEdges(m);
    for (const auto& [e, count] : edges) ASSERT_EQ(count, 1);
    EXPECT_EQ(testing::openEdges(m), 16u * std::size_t(n));
  }
}

TEST(Teapot, NormalsAreUnitFiniteAndOnTheWindingsSide) {
  // Every normal is a finite unit vector (no NaN at the poles, where S_u x S_v vanishes), and on
  // the front side of each triangle that uses it.
  Mesh m = makeTeapot(10);
  for (std::size_t i = 0; i < m.normals.size(); ++i) {
    const vec3& n = m.normals[i];
    ASSERT_TRUE(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z)) << "vertex " << i;
    ASSERT_NEAR(glm::length(n), 1.0f, 1e-5f) << "vertex " << i;
  }
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]], c = m.positions[m.indices[3 * t + 2]];
    vec3 f = glm::normalize(glm::cross(b - a, c - a));
    for (int k = 0; k < 3; ++k) ASSERT_GT(glm::dot(f, m.normals[m.indices[3 * t + std::size_t(k)]]), 0.0f) << "triangle " << t;
  }
}

TEST(Teapot, PolesHaveTheAxisAsNormal) {
  // The knob's top and the bottom are (nearly) surfaces of revolution around the axis: the limit
  // normal at the pole is +y at the knob (0, 3.15, 0) and -y at the bottom (0, 0, 0); N vertices per
  // pole patch sit on the pole. The normals one row away (v = 1/N) lean from the axis by no more
  // than about 0.75/N: near the pole the knob's profile (control points (0, 3.15), (0.8, 3.15),
  // (0, 2.85), (0.2, 2.7) in (r, height)) is r = 2.4 v, height = 3.15 - 0.9 v^2, slope -0.75 v;
  // the bottom's (0, 0), (1.425, 0), (1.5, 0.075), (1.5, 0.15) has r = 4.275 v, height 0.225 v^2,
  // slope 0.105 v. So the pole's normal continues its neighbours': no dark spot.
  for (int n : {4, 16, 64}) {
    SCOPED_TRACE("level " + std::to_string(n));
    Mesh m = makeTeapot(n);
    int top = 0, bottom = 0;
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
      const vec3 &p = m.positions[i], &nrm = m.normals[i];
      if (p == vec3(0.0f, 3.15f, 0.0f)) {
        ++top;
        EXPECT_NEAR(nrm.y, 1.0f, 1e-6f) << "vertex " << i;
      } else if (p == vec3(0.0f)) {
        ++bottom;
        EXPECT_NEAR(nrm.y, -1.0f, 1e-6f) << "vertex " << i;
      }
    }
    EXPECT_EQ(top, 4 * n);
    EXPECT_EQ(bottom, 4 * n);
    if (n < 16) continue;
    for (int p : {20, 21, 22, 23, 28, 29, 30, 31})
      for (int j = 0; j <= n; ++j) {
        const vec3& nrm = m.normals[indexOf(n, p, 1, j)];
        EXPECT_GT(p < 28 ? nrm.y : -nrm.y, std::cos(1.0f / float(n))) << "patch " << p << " column " << j;
      }
  }
}

TEST(Teapot, NormalsPointOutward) {
  // Each part's normals point away from a point inside that part:
  // Body 4-11, lid 24-27 and bottom 28-31: away from the axis point (0, 1.2, 0).
  // Rim 0-3 (a lip curling over from the inside wall at r = 1.4 to the outside at r = 1.5, at
  // height 2.4) and the spout's tip 18-19 (a lip from the outside ring at height 2.4 over to the
  // inside one at the same height): away from the lip's base, the midpoint of the first and last
  // rows' points in the same column (for the rim: r = 1.45 in the vertex's azimuth, height 2.4).
  // Knob 20-23 (profile (0, 3.15), (0.8, 3.15), (0, 2.85), (0.2, 2.7) in (r, height)): away from
  // (0, 2.8, 0); at the neck, tangent 3 (P3 - P2) = (0.6, -0.45), normal (0.6, 0.8), and
  // (0.2, -0.1) . (0.6, 0.8) = 0.04 > 0.
  // Handle 12-15 and the spout's body 16-17 are tubes, u around (patch pairs 12|13, 14|15, 16|17),
  // v along: away from the centre of the cross-section at the same v, the mean of both patches' row.
  const int n = 12;
  Mesh m = makeTeapot(n);
  auto grid = layout(n);
  ASSERT_EQ(grid.size(), m.positions.size());
  for (std::size_t k = 0; k < grid.size(); ++k) {
    const auto [p, i, j] = grid[k];
    const vec3 &pos = m.positions[k], &nrm = m.normals[k];
    vec3 centre;
    if (p < 4 || p == 18 || p == 19) {
      centre = 0.5f * (m.positions[indexOf(n, p, 0, j)] + m.positions[indexOf(n, p, n, j)]);
    } else if (p < 12 || p >= 24) {
      centre = vec3(0.0f, 1.2f, 0.0f);
    } else if (p >= 20) {
      centre = vec3(0.0f, 2.8f, 0.0f);
    } else {
      int first = p - p % 2;
      centre = vec3(0.0f);
      for (int q : {first, first + 1})
        for (int c = 0; c <= n; ++c) centre += m.positions[indexOf(n, q, i, c)];
      centre /= float(2 * (n + 1));
    }
    EXPECT_GT(glm::dot(nrm, pos - centre), 0.0f) << "patch " << p << " row " << i << " column " << j;
  }
}

TEST(Teapot, NormalsArePerpendicularToTheSurface) {
  // Exact derivative normals: a central difference between a vertex's grid neighbours is tangent
  // to within O(h^2), so its cosine with the normal is small (h = 1/64), away from the poles.
  const int n = 64;
  Mesh m = makeTeapot(n);
  double worst = 0.0;
  for (int p = 0; p < 32; ++p)
    for (int i = 1; i < n; ++i)
      for (int j = 1; j < n; ++j) {
        vec3 nrm = m.normals[indexOf(n, p, i, j)];
        vec3 du = m.positions[indexOf(n, p, i, j + 1)] - m.positions[indexOf(n, p, i, j - 1)];
        vec3 dv = m.positions[indexOf(n, p, i + 1, j)] - m.positions[indexOf(n, p, i - 1, j)];
        for (const vec3& d : {du, dv})
          if (glm::length(d) > 1e-6f) worst = std::max(worst, double(std::fabs(glm::dot(nrm, glm::normalize(d)))));
      }
  EXPECT_LT(worst, 0.01);
}

TEST(Teapot, LayoutMatchesTheGridAtTheCorners) {
  // The documented layout, checked on known control points (mesh = data (x, z, -y)): patch 0's
  // first vertex is point 1 (1.4, 0, 2.4) -> (1.4, 2.4, 0); its last, point 16 (0, -1.5, 2.4) ->
  // (0, 2.4, 1.5); patch 12's (handle) last is point 136 (-3, 0, 1.8) -> (-3, 1.8, 0); patch 20's
  // first is the knob pole 204 -> (0, 3.15, 0) and its last point 215 (0, -0.2, 2.7) -> (0, 2.7, 0.2).
  const int n = 6;
  Mesh m = makeTeapot(n);
  auto at = [&](int p, int i, int j) { return m.positions[indexOf(n, p, i, j)]; };
  EXPECT_EQ(at(0, 0, 0), vec3(1.4f, 2.4f, 0.0f));
  EXPECT_EQ(at(0, n, n), vec3(0.0f, 2.4f, 1.5f));
  EXPECT_EQ(at(12, n, n), vec3(-3.0f, 1.8f, 0.0f));
  EXPECT_EQ(at(20, 0, 0), vec3(0.0f, 3.15f, 0.0f));
  EXPECT_EQ(at(20, n, n), vec3(0.0f, 2.7f, 0.2f));
}

TEST(Teapot, TexcoordsAreEachPatchsParameters) {
  // Vertex (i, j) of a patch's grid has (s, t) = (u, v) = (j, i) / level; the pole patches leave out
  // the last vertex of their pole row, which shifts the rest but not their parameters.
  const int n = 6;
  Mesh m = makeTeapot(n);
  ASSERT_EQ(m.texcoords.size(), m.positions.size());
  auto st = [&](int p, int i, int j) { return m.texcoords[indexOf(n, p, i, j)]; };
  EXPECT_EQ(st(0, 0, 0), glm::vec2(0.0f, 0.0f));
  EXPECT_EQ(st(0, n, n), glm::vec2(1.0f, 1.0f));
  EXPECT_EQ(st(0, 2, 3), glm::vec2(0.5f, float(2.0 / 6.0)));
  EXPECT_EQ(st(12, n, 0), glm::vec2(0.0f, 1.0f));
  EXPECT_EQ(st(20, 0, 0), glm::vec2(0.0f, 0.0f));
  EXPECT_EQ(st(20, 1, 0), glm::vec2(0.0f, float(1.0 / 6.0)));
  EXPECT_EQ(st(20, n, n), glm::vec2(1.0f, 1.0f));
  for (const glm::vec2& t : m.texcoords) {
    ASSERT_TRUE(t.x >= 0.0f && t.x <= 1.0f && t.y >= 0.0f && t.y <= 1.0f);
  }
}

}  // namespace
}  // namespace glint
