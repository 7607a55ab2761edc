// glint explain --backend gl: the pixel reported is the gl backend's rendered pixel, and the terms
// (the raster backend's) explain it within the suite's tolerance of 3/255 at lit pixels.
#include "gl_test_util.h"

#include <glint/explain.h>
#include <glint/io.h>
#include <glint/renderer.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

namespace fs = std::filesystem;
using namespace glint;

TEST(ExplainGl, PixelIsTheGlBackendsPixel) {
  int checked = 0;
  for (const char* file : {"spotlights.json", "ggx.json", "textures.json", "two_sided.json"}) {
    Scene s = loadScene(fs::path(GLINT_SOURCE_DIR) / "scenes" / file);
    s.image.width /= 4;
    s.image.height /= 4;
    for (Shading shading : {Shading::Gouraud, Shading::Phong}) {
      const Scene shaded = gltest::withShading(s, shading);
      const std::unique_ptr<Renderer> gl = makeRenderer(Backend::Gl, shaded);
      const Image frame = renderImage(*gl);
      PixelExplainer explainer(shaded, Backend::Gl);
      for (auto [fx, fy] : {std::pair{0.5, 0.5}, std::pair{0.3, 0.6}, std::pair{0.7, 0.4}}) {
        const int x = int(fx * shaded.image.width), y = int(fy * shaded.image.height);
        const PixelExplanation e = explainer.explain(x, y);
        const std::uint8_t* p = frame.pixel(x, y);
        for (int c = 0; c < 4; ++c) {
          EXPECT_EQ(e.rgba8[std::size_t(c)], p[c]) << file << " " << x << "," << y;
          EXPECT_LE(std::abs(int(e.raster[std::size_t(c)]) - int(p[c])), gltest::kTolerance) << file << " " << x << "," << y;
        }
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 24);
}
