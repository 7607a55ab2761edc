// render.polygon_mode against Mesa (llvmpipe) pixel by pixel: which pixels the lines and points
// cover, and the colours of those both cover. The differential suite holds the polygon-mode scenes
// to its usual tolerance; this test pins what remains: the pixels covered by one side only and the
// pixels both cover whose colours differ by more than 3/255, each bounded by the count measured.
#include "mesa_gl.h"
#include "mesa_test_util.h"

#include <glint/io.h>
#include <glint/raster.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace glint::mesa::test {
namespace {

struct Coverage {
  int glintOnly = 0, mesaOnly = 0;  // pixels one image draws and the other leaves as background
  int colour = 0;                   // drawn in both, a channel off by more than 3/255
};

Coverage compareCoverage(const Scene& scene, const Image& glint, const Image& mesa) {
  const Image bg = [&] {
    Scene empty = scene;
    empty.objects.clear();
    return rasterize(empty);
  }();
  Coverage c;
  for (int y = 0; y < glint.height; ++y)
    for (int x = 0; x < glint.width; ++x) {
      const std::uint8_t *g = glint.pixel(x, y), *m = mesa.pixel(x, y), *b = bg.pixel(x, y);
      const bool gDrawn = std::memcmp(g, b, 3) != 0, mDrawn = std::memcmp(m, b, 3) != 0;
      if (gDrawn && !mDrawn) ++c.glintOnly;
      if (mDrawn && !gDrawn) ++c.mesaOnly;
      if (gDrawn && mDrawn)
        for (int k = 0; k < 3; ++k)
          if (std::abs(int(g[k]) - int(m[k])) > 3) {
            ++c.colour;
            break;
          }
    }
  return c;
}

// Measured with Mesa 22.3.6 (llvmpipe). What differs: llvmpipe's line set-up (lp_setup_line.c)
// approximates the diamond-exit rule in floating point, deciding each end by its own tests and
// then rasterizing a parallelogram with its triangle fill convention, so where an edge passes
// exactly through a diamond's corner or ends on its boundary it breaks ties its own way; GL allows
// that (§3.4.1: a fragment set within one pixel of the rule's, one fragment more or less per
// segment). 20's coverage is llvmpipe's exactly; 21 (a torus, symmetric about the view, 11
// pixels) and 22 (2) differ in single line pixels, not each analysed; the colour differences are
// pixels that two primitives share where a depth tie went the other way (1 in 20, 2 in 22).
struct Bound {
  const char* scene;
  int coverage;  // glintOnly + mesaOnly, at most
  int colour;    // at most
};

class MesaPolygonMode : public ::testing::TestWithParam<Bound> {};

TEST_P(MesaPolygonMode, CoverageAndColoursWithinTheMeasuredBounds) {
  const Bound& want = GetParam();
  const Scene scene = loadScene(sceneDir() / want.scene);
  const Image mesa = renderWithMesa(scene);
  const Image glint = rasterize(scene);
  const Coverage c = compareCoverage(scene, glint, mesa);
  std::printf("[ polygon  ] %s: %d pixels drawn by glint only, %d by Mesa only, %d drawn by both with colours off by more than 3/255\n",
              want.scene, c.glintOnly, c.mesaOnly, c.colour);
  if (std::getenv("GLINT_MESA_DUMP")) {
    const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "glint_mesa_polygon" / want.scene;
    std::filesystem::create_directories(dir);
    writePng(dir / "glint.png", glint);
    writePng(dir / "mesa.png", mesa);
    writePng(dir / "diff.png", diffImage(glint, mesa));
  }
  EXPECT_LE(c.glintOnly + c.mesaOnly, want.coverage);
  EXPECT_LE(c.colour, want.colour);
}

INSTANTIATE_TEST_SUITE_P(Scenes, MesaPolygonMode,
                         ::testing::Values(Bound{"20_polygon_line.json", 0, 1}, Bound{"21_polygon_point.json", 11, 0},
                                           Bound{"22_polygon_line_cull.json", 2, 2}),
                         [](const ::testing::TestParamInfo<Bound>& info) {
                           return testName(sceneDir() / info.param.scene);
                         });

// Single triangles in line and point mode on a pixel grid (orthographic, world x/y = window
// pixels), vertices on the 1/256 grid both snap to: glint's diamond-exit pixels against
// llvmpipe's, triangle by triangle.
Scene gridScene(int size) {
  Scene s;
  s.image.width = s.image.height = size;
  s.image.background = glm::vec4(0, 0, 0, 1);
  s.camera.projection = Projection::Orthographic;
  s.camera.left = 0;
  s.camera.right = float(size);
  s.camera.bottom = 0;
  s.camera.top = float(size);
  s.camera.near = 0.5f;
  s.camera.far = 10.0f;
  s.camera.eye = {0, 0, 1};
  s.camera.center = {0, 0, 0};
  s.lightModel.ambient = glm::vec4(0, 0, 0, 1);
  return s;
}

struct GridResult {
  int triangles = 0, differing = 0, pixels = 0, extra = 0, missing = 0;
};

GridResult compareGrid(PolygonMode mode, int count, unsigned seed, int denominator, bool verbose) {
  GridResult r;
  std::uint32_t state = seed;
  auto next = [&] {
    state = state * 1664525u + 1013904223u;
    return state >> 8;
  };
  constexpr int kSize = 32;
  for (int i = 0; i < count; ++i) {
    Scene s = gridScene(kSize);
    s.render.polygonMode = {mode, mode};
    auto mesh = std::make_shared<Mesh>();
    for (int k = 0; k < 3; ++k) {
      // Coordinates in [2, 30) on a grid of 1/denominator pixel.
      const float x = 2.0f + float(next() % (28u * unsigned(denominator))) / float(denominator);
      const float y = 2.0f + float(next() % (28u * unsigned(denominator))) / float(denominator);
      mesh->positions.push_back({x, y, 0});
      mesh->normals.push_back({0, 0, 1});
      mesh->indices.push_back(std::uint32_t(k));
    }
    Object o;
    o.mesh = mesh;
    o.material.ambient = glm::vec4(0, 0, 0, 1);
    o.material.diffuse = glm::vec4(0, 0, 0, 1);
    o.material.specular = glm::vec4(0, 0, 0, 1);
    o.material.emission = glm::vec4(1, 1, 1, 1);
    o.shading = Shading::Flat;
    s.objects.push_back(o);
    const Image g = rasterize(s), m = renderWithMesa(s);
    ++r.triangles;
    int diff = 0;
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) {
        const bool a = g.pixel(x, y)[0] > 0, b = m.pixel(x, y)[0] > 0;
        r.pixels += a;
        if (a && !b) ++r.extra;
        if (b && !a) ++r.missing;
        if (a != b) {
          ++diff;
          if (verbose)
            std::printf("  pixel (%d, %d) GL row %d: glint %d mesa %d\n", x, y, kSize - 1 - y, int(a), int(b));
        }
      }
    if (diff) {
      ++r.differing;
      if (verbose) {
        std::printf("  triangle %d:", i);
        for (const glm::vec3& p : mesh->positions) std::printf(" (%.6f, %.6f)", p.x, p.y);
        std::printf("\n");
      }
    }
  }
  return r;
}

// Lines: with vertices anywhere on the 1/256 grid, 5 of the 300 triangles differ from llvmpipe by
// one pixel (6 pixels of 10,861: its float end tests round differently); with vertices on half and
// quarter pixels, where edges run through diamond corners and end on diamond boundaries, ties are
// everywhere and llvmpipe's tie-breaking is not the rule's perturbation: 257 and 149 pixels of
// ~11,050 (2.3% and 1.3%; GL's own rule, tested by hand in tests/raster/polygon_mode_test.cpp,
// is what glint follows). The bounds are those counts: a change to either side shows here.
int kLineBound(int denominator) { return denominator == 256 ? 6 : denominator == 2 ? 257 : 149; }

TEST(MesaPolygonModeGrid, LinePixelsAsLlvmpipe) {
  const bool verbose = std::getenv("GLINT_MESA_VERBOSE") != nullptr;
  for (int denominator : {256, 2, 4}) {
    const GridResult r = compareGrid(PolygonMode::Line, 300, 7u + unsigned(denominator), denominator, verbose);
    std::printf("[ grid     ] lines, vertices on 1/%d px: %d of %d triangles differ; %d pixels glint only, %d Mesa only (of %d)\n",
                denominator, r.differing, r.triangles, r.extra, r.missing, r.pixels);
    EXPECT_LE(r.extra + r.missing, kLineBound(denominator));
  }
}

TEST(MesaPolygonModeGrid, PointPixelsAsLlvmpipe) {
  const bool verbose = std::getenv("GLINT_MESA_VERBOSE") != nullptr;
  for (int denominator : {256, 2, 4}) {
    const GridResult r = compareGrid(PolygonMode::Point, 300, 11u + unsigned(denominator), denominator, verbose);
    std::printf("[ grid     ] points, vertices on 1/%d px: %d of %d triangles differ; %d pixels glint only, %d Mesa only (of %d)\n",
                denominator, r.differing, r.triangles, r.extra, r.missing, r.pixels);
    EXPECT_EQ(r.extra + r.missing, 0);  // points of size 1: exactly llvmpipe's
  }
}

}  // namespace
}  // namespace glint::mesa::test
