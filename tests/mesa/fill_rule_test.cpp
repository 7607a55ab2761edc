// Rasterization coverage against Mesa (llvmpipe): which pixels a triangle owns when pixel centres
// lie exactly on its edges. OpenGL (2.1 §3.5.1) requires only that triangles sharing an edge cover
// each pixel once; the rule itself is implementation's choice, and glint follows Mesa's.
//
// The scenes map object coordinates straight to GL window coordinates (orthographic 0..W, 0..H,
// y up), and colour comes from emission alone, so a covered pixel is exactly the emission colour.
#include "mesa_gl.h"

#include <glint/raster.h>

#include <gtest/gtest.h>

#include <random>
#include <sstream>

namespace glint::mesa::test {
namespace {

constexpr int kSize = 16;

Scene windowScene(int w, int h) {
  Scene s;
  s.image.width = w;
  s.image.height = h;
  s.camera.projection = Projection::Orthographic;
  s.camera.left = 0.0f;
  s.camera.right = float(w);
  s.camera.bottom = 0.0f;
  s.camera.top = float(h);
  s.camera.near = 1.0f;
  s.camera.far = 10.0f;
  s.lightModel.ambient = {0.0f, 0.0f, 0.0f, 1.0f};
  return s;
}

// Adds a triangle given in GL window coordinates (y up), in its own object.
void addTriangle(Scene& s, glm::vec2 a, glm::vec2 b, glm::vec2 c, glm::vec4 emission) {
  auto m = std::make_shared<Mesh>();
  m->positions = {{a, 0.0f}, {b, 0.0f}, {c, 0.0f}};
  m->normals.assign(3, {0.0f, 0.0f, 1.0f});
  m->indices = {0, 1, 2};
  Object o;
  o.mesh = m;
  o.material.ambient = o.material.diffuse = {0.0f, 0.0f, 0.0f, 1.0f};
  o.material.emission = emission;
  s.objects.push_back(o);
}

// A text picture of an image: 'A' red, 'B' green, '.' background; top row first.
std::string picture(const Image& img) {
  std::ostringstream out;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t* p = img.pixel(x, y);
      out << (p[0] ? (p[1] ? '2' : 'A') : (p[1] ? 'B' : '.'));
    }
    out << "   GL y = " << img.height - 1 - y << "\n";
  }
  return out.str();
}

// A square [2.5, 12.5]^2, every edge through pixel centres, split along its diagonal into A (lower
// right) and B (upper left), each drawn alone.
Scene squareHalf(bool lowerRight) {
  Scene s = windowScene(kSize, kSize);
  if (lowerRight)
    addTriangle(s, {2.5f, 2.5f}, {12.5f, 2.5f}, {12.5f, 12.5f}, {1, 0, 0, 1});
  else
    addTriangle(s, {2.5f, 2.5f}, {12.5f, 12.5f}, {2.5f, 12.5f}, {0, 1, 0, 1});
  return s;
}

bool covered(const Image& img, int x, int y) { return img.pixel(x, y)[0] || img.pixel(x, y)[1]; }

TEST(MesaFillRule, SharedEdgeCoveredOnceByMesa) {
  const Image a = renderWithMesa(squareHalf(true)), b = renderWithMesa(squareHalf(false));
  int both = 0, none = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      // Pixel centre (x + 0.5, GL y + 0.5) strictly inside the square is covered exactly once.
      const int glY = kSize - 1 - y;
      const bool inside = x >= 3 && x <= 11 && glY >= 3 && glY <= 11;
      both += covered(a, x, y) && covered(b, x, y);
      none += inside && !covered(a, x, y) && !covered(b, x, y);
    }
  EXPECT_EQ(both, 0);
  EXPECT_EQ(none, 0);
}

TEST(MesaFillRule, GlintOwnsTheSamePixelsAsMesa) {
  for (bool lowerRight : {true, false}) {
    const Scene s = squareHalf(lowerRight);
    const Image mesa = renderWithMesa(s), glint = rasterize(s);
    EXPECT_EQ(mesa.rgba, glint.rgba) << (lowerRight ? "lower-right" : "upper-left") << " half of the square\nMesa:\n"
                                     << picture(mesa) << "glint:\n" << picture(glint);
  }
}

// Random triangles with vertices on a grid of `step` pixels; returns how many of `count` differ
// from Mesa in coverage, reporting the first few.
int gridMismatches(float step, int count, unsigned seed) {
  constexpr int kGridSize = 32;  // a power of two: the window transform is exact, so ties stay ties
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> coord(0, int(float(kGridSize) / step));
  int mismatches = 0;
  for (int trial = 0; trial < count; ++trial) {
    Scene s = windowScene(kGridSize, kGridSize);
    glm::vec2 v[3];
    for (auto& p : v) p = {float(coord(rng)) * step, float(coord(rng)) * step};
    addTriangle(s, v[0], v[1], v[2], {1, 0, 0, 1});
    const Image mesa = renderWithMesa(s), glint = rasterize(s);
    if (mesa.rgba != glint.rgba && ++mismatches <= 3)
      ADD_FAILURE() << "triangle (" << v[0].x << "," << v[0].y << ") (" << v[1].x << "," << v[1].y << ") (" << v[2].x
                    << "," << v[2].y << ") in GL window coordinates\nMesa:\n"
                    << picture(mesa) << "glint:\n" << picture(glint);
  }
  return mismatches;
}

// Vertices on a half-pixel grid: edges (horizontal, vertical and diagonal) often pass through
// pixel centres exactly, so coverage depends on the fill rule alone.
TEST(MesaFillRule, HalfPixelGridTrianglesMatchMesa) { EXPECT_EQ(gridMismatches(0.5f, 100, 12345), 0) << "of 100 triangles"; }

// Vertices halfway between 1/256 sub-pixel positions: the snapping must round ties as Mesa does.
TEST(MesaFillRule, SubPixelTieTrianglesMatchMesa) {
  EXPECT_EQ(gridMismatches(1.0f / 512.0f, 100, 777), 0) << "of 100 triangles";
}

// Arbitrary sub-pixel positions.
TEST(MesaFillRule, FineGridTrianglesMatchMesa) { EXPECT_EQ(gridMismatches(1.0f / 1000.0f, 100, 4242), 0) << "of 100 triangles"; }

// Triangles at most about two pixels across, 64 to a window (one per 4x4 cell), on a grid of
// 1/8 pixel (so edges often pass through pixel centres exactly): most cover no pixel centre or
// one to four of them, the triangles set-up drops early when they cover none of the at most 2x2
// centres in their bounds. Returns how many of `windows` windows differ from Mesa.
int tinyMismatches(int windows, unsigned seed) {
  constexpr int kGridSize = 32, kCell = 4;
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> offset(0, 2 * 8);  // 0 .. 2 px in 1/8 px
  int mismatches = 0, coveredPixels = 0;
  for (int trial = 0; trial < windows; ++trial) {
    Scene s = windowScene(kGridSize, kGridSize);
    for (int cy = 0; cy < kGridSize; cy += kCell)
      for (int cx = 0; cx < kGridSize; cx += kCell) {
        glm::vec2 v[3];
        for (auto& p : v) p = {float(cx) + 0.5f + float(offset(rng)) / 8.0f, float(cy) + 0.5f + float(offset(rng)) / 8.0f};
        addTriangle(s, v[0], v[1], v[2], {1, 0, 0, 1});
      }
    const Image mesa = renderWithMesa(s), glint = rasterize(s);
    for (int y = 0; y < kGridSize; ++y)
      for (int x = 0; x < kGridSize; ++x) coveredPixels += covered(mesa, x, y);
    if (mesa.rgba != glint.rgba && ++mismatches <= 3)
      ADD_FAILURE() << "window " << trial << "\nMesa:\n" << picture(mesa) << "glint:\n" << picture(glint);
  }
  EXPECT_GT(coveredPixels, windows * 10) << "too few pixels covered to test tiny triangles";
  return mismatches;
}

TEST(MesaFillRule, TinyTrianglesMatchMesa) { EXPECT_EQ(tinyMismatches(20, 2026), 0) << "of 20 windows of 64 triangles"; }

}  // namespace
}  // namespace glint::mesa::test
