// render.polygon_mode in the rasterizer (glPolygonMode, OpenGL 2.1 §3.5.4): the exact pixels of
// width-1 lines by the diamond-exit rule (§3.4.1) and of size-1 points (§3.3), worked out by hand,
// colours along an edge, the flat colour of the provoking vertex, and facing and culling.
#include <glint/raster.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <utility>

namespace glint {
namespace {

// A camera whose world x/y are OpenGL window coordinates in pixels (y up), looking down -z.
Scene pixelScene(int w, int h) {
  Scene s;
  s.image.width = w;
  s.image.height = h;
  s.camera.projection = Projection::Orthographic;
  s.camera.left = 0;
  s.camera.right = float(w);
  s.camera.bottom = 0;
  s.camera.top = float(h);
  s.camera.near = 0.5f;
  s.camera.far = 10.0f;
  s.camera.eye = {0, 0, 1};
  s.camera.center = {0, 0, 0};
  return s;
}

// Unlit triangles with a colour per vertex.
void addUnlit(Scene& s, std::vector<glm::vec3> pts, std::vector<glm::vec4> colors, Shading shading = Shading::Gouraud) {
  auto mesh = std::make_shared<Mesh>();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    mesh->positions.push_back(pts[i]);
    mesh->normals.push_back({0, 0, 1});
    mesh->colors.push_back(colors[i % colors.size()]);
    mesh->indices.push_back(std::uint32_t(i));
  }
  Object o;
  o.mesh = mesh;
  o.lighting = false;
  o.shading = shading;
  s.objects.push_back(o);
}

using Pixels = std::set<std::pair<int, int>>;  // (x, GL row: y up)

Pixels lit(const Image& img) {
  Pixels p;
  for (int row = 0; row < img.height; ++row)
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t* c = img.pixel(x, row);
      if (c[0] || c[1] || c[2]) p.insert({x, img.height - 1 - row});
    }
  return p;
}

const std::uint8_t* at(const Image& img, int x, int glRow) { return img.pixel(x, img.height - 1 - glRow); }

const glm::vec4 kWhite{1, 1, 1, 1};

// A counter-clockwise (front-facing) triangle with its vertices on pixel centres:
// a = (1.5, 1.5), b = (8.5, 1.5), c = (1.5, 6.5). By the diamond-exit rule, each edge gives the
// pixels whose diamonds it crosses, less the one holding its end point:
//   a->b, horizontal: the columns with centres in [1.5, 8.5), row 1: (1..7, 1);
//   b->c, x-major, y = 1.5 + (8.5 - x) * 5/7 at centres x = 7.5 .. 1.5: 2.21, 2.93, 3.64, 4.36,
//         5.07, 5.79, 6.5 -> rows 2, 2, 3, 4, 5, 5, (6: c's own diamond, not drawn), plus b's
//         diamond (8, 1), the start, outside the column range [1.5, 8.5);
//   c->a, vertical: the rows with centres in [1.5, 6.5), column 1, less a's diamond (1, 1), plus
//         c's diamond (1, 6): (1, 2..6).
// 19 pixels; every vertex's pixel comes from the edge that starts there.
const std::vector<glm::vec3> kTriangle = {{1.5f, 1.5f, 0}, {8.5f, 1.5f, 0}, {1.5f, 6.5f, 0}};

TEST(RasterPolygonMode, LineTriangleDiamondExitPixelsByHand) {
  Scene s = pixelScene(10, 8);
  s.render.polygonMode = {PolygonMode::Line, PolygonMode::Line};
  addUnlit(s, kTriangle, {kWhite});
  Pixels want;
  for (int x = 1; x <= 7; ++x) want.insert({x, 1});
  for (auto p : {std::pair{8, 1}, {7, 2}, {6, 2}, {5, 3}, {4, 4}, {3, 5}, {2, 5}}) want.insert(p);
  for (int y = 2; y <= 6; ++y) want.insert({1, y});
  EXPECT_EQ(want.size(), 19u);
  EXPECT_EQ(lit(rasterize(s)), want);
}

// Ties: an edge through pixel boundaries. Endpoints perturbed by -(e, e^2) move an x-major line
// by slope*e - e^2 in y, so at a boundary a positive slope takes the upper row, a negative or zero
// one the lower; a y-major line moves by -e in x and takes the left column.
// The triangle (1.5, 1) (9.5, 5) (1.5, 5), counter-clockwise:
//   (1.5,1)->(9.5,5), slope 1/2: y at centres 1.5 .. 8.5 = 1, 1.5, 2, 2.5, 3, 3.5, 4, 4.5: rows
//       1 (tie, up), 1, 2 (tie), 2, 3 (tie), 3, 4 (tie), 4; its start lies on the boundary between
//       pixels (1, 0) and (1, 1): in neither diamond once perturbed left, so no extra pixel;
//   (9.5,5)->(1.5,5), horizontal on the boundary y = 5: slope 0 takes the lower row 4 for the
//       columns 1..8 (centres 1.5 .. 8.5 in [1.5, 9.5));
//   (1.5,5)->(1.5,1), vertical through centres x = 1.5: rows with centres in [1, 5): 1..4,
//       column 1.
TEST(RasterPolygonMode, LineTiesFollowThePerturbation) {
  Scene s = pixelScene(12, 8);
  s.render.polygonMode = {PolygonMode::Line, PolygonMode::Line};
  addUnlit(s, {{1.5f, 1, 0}, {9.5f, 5, 0}, {1.5f, 5, 0}}, {kWhite});
  Pixels want;
  const int rows[8] = {1, 1, 2, 2, 3, 3, 4, 4};
  for (int x = 1; x <= 8; ++x) want.insert({x, rows[x - 1]});
  for (int x = 1; x <= 8; ++x) want.insert({x, 4});
  for (int y = 1; y <= 4; ++y) want.insert({1, y});
  EXPECT_EQ(lit(rasterize(s)), want);
}

// Points of size 1: the pixel holding each vertex, floor(x_w), floor(y_w); a vertex on pixel
// corners (3, 3) goes to pixel (3, 3).
TEST(RasterPolygonMode, PointTriangleLightsItsVerticesPixels) {
  Scene s = pixelScene(12, 10);
  s.render.polygonMode = {PolygonMode::Point, PolygonMode::Point};
  addUnlit(s, {{3, 3, 0}, {9.7f, 3.2f, 0}, {3.5f, 8.99f, 0}}, {kWhite});
  EXPECT_EQ(lit(rasterize(s)), (Pixels{{3, 3}, {9, 3}, {3, 8}}));
}

// Gouraud along an edge: t from the fragment centre's projection onto the edge (§3.4.1 eq. 3.6).
// On a->b (red to green) the pixel (x, 1) has t = (x + 0.5 - 1.5) / 7. Flat: every fragment of
// every edge takes the provoking (last) vertex's colour, blue.
TEST(RasterPolygonMode, LineColoursInterpolateAlongTheEdgeOrTakeTheProvokingVertex) {
  const std::vector<glm::vec4> rgb = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}};
  Scene s = pixelScene(10, 8);
  s.render.polygonMode = {PolygonMode::Line, PolygonMode::Line};
  addUnlit(s, kTriangle, rgb);
  const Image img = rasterize(s);
  for (int x = 1; x <= 7; ++x) {
    const float t = float(x - 1) / 7.0f;
    EXPECT_NEAR(at(img, x, 1)[0], (1 - t) * 255.0f, 1.0f) << x;
    EXPECT_NEAR(at(img, x, 1)[1], t * 255.0f, 1.0f) << x;
    EXPECT_EQ(at(img, x, 1)[2], 0) << x;
  }
  Scene f = pixelScene(10, 8);
  f.render.polygonMode = {PolygonMode::Line, PolygonMode::Line};
  addUnlit(f, kTriangle, rgb, Shading::Flat);
  const Image flat = rasterize(f);
  for (auto [x, y] : lit(flat)) {
    EXPECT_EQ(at(flat, x, y)[0], 0);
    EXPECT_EQ(at(flat, x, y)[1], 0);
    EXPECT_EQ(at(flat, x, y)[2], 255);
  }
  EXPECT_EQ(lit(flat).size(), 19u);
}

// Facing decides the mode, after culling: a front (counter-clockwise) and a back (clockwise)
// triangle side by side, front as lines, back filled.
TEST(RasterPolygonMode, FacingPicksTheModeAndCullingComesFirst) {
  const std::vector<glm::vec3> both = {{1.5f, 1.5f, 0}, {8.5f, 1.5f, 0}, {1.5f, 6.5f, 0},      // front
                                       {11.5f, 1.5f, 0}, {11.5f, 6.5f, 0}, {18.5f, 1.5f, 0}};  // back
  auto make = [&](Cull cull) {
    Scene s = pixelScene(20, 8);
    s.render.cull = cull;
    s.render.polygonMode = {PolygonMode::Line, PolygonMode::Fill};
    addUnlit(s, both, {kWhite});
    return lit(rasterize(s));
  };
  auto inFront = [](const Pixels& p) { return std::count_if(p.begin(), p.end(), [](auto q) { return q.first < 10; }); };
  auto inBack = [](const Pixels& p) { return std::count_if(p.begin(), p.end(), [](auto q) { return q.first >= 10; }); };
  const Pixels none = make(Cull::None), back = make(Cull::Back), front = make(Cull::Front);
  EXPECT_EQ(inFront(none), 19);  // the outline above
  EXPECT_TRUE(none.count({4, 2}) == 0);  // inside the front triangle: not filled
  EXPECT_TRUE(none.count({13, 2}) == 1);  // inside the back triangle: filled
  EXPECT_GT(inBack(none), 10);
  EXPECT_EQ(inFront(back), 19);
  EXPECT_EQ(inBack(back), 0);
  EXPECT_EQ(inFront(front), 0);
  EXPECT_EQ(inBack(front), inBack(none));
}

// A line in front of a filled triangle wins the depth test; behind it, it is hidden. A triangle
// clipped by the viewport's side shows no edge along it (as Mesa and NVIDIA draw, not §2.14.8's
// boundary flag), and the piece of a cut edge is drawn as the whole edge would show: the pixel
// holding the cut point (10, 1.5), whose diamond would end the piece, stays drawn.
TEST(RasterPolygonMode, LinesAreDepthTestedAndClipEdgesHidden) {
  Scene s = pixelScene(10, 8);
  s.render.polygonMode = {PolygonMode::Line, PolygonMode::Fill};
  // A back-facing (clockwise) filled quad behind (z = -2), red; the front outline at z = 0.
  addUnlit(s, {{0, 0, -2}, {0, 8, -2}, {10, 0, -2}, {10, 0, -2}, {0, 8, -2}, {10, 8, -2}}, {{1, 0, 0, 1}});
  addUnlit(s, kTriangle, {{0, 1, 0, 1}});
  const Image img = rasterize(s);
  EXPECT_EQ(at(img, 4, 1)[1], 255);  // the outline, in front
  EXPECT_EQ(at(img, 4, 1)[0], 0);
  EXPECT_EQ(at(img, 4, 2)[0], 255);  // inside the outline: the quad behind
  Scene c = pixelScene(10, 8);
  c.render.polygonMode = {PolygonMode::Line, PolygonMode::Line};
  addUnlit(c, {{2.5f, 1.5f, 0}, {14.5f, 1.5f, 0}, {2.5f, 6.5f, 0}}, {kWhite});
  const Pixels p = lit(rasterize(c));
  // The bottom edge: columns 2..9 of row 1; the slanted edge leaves the viewport at
  // y = 1.5 + 4.5 * 5/12 = 3.375, in column 9 row 3 (y = 3.58 at its centre); nothing joins them
  // along x = 10, so (9, 2) stays dark.
  for (int x = 2; x <= 9; ++x) EXPECT_TRUE(p.count({x, 1}) == 1) << x;
  EXPECT_TRUE(p.count({9, 3}) == 1);
  EXPECT_TRUE(p.count({9, 2}) == 0);
}

}  // namespace
}  // namespace glint
