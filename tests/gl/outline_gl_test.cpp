// Outlines in the gl backend (gl/outline_pass.cpp): the pixel sets worked out by hand for the
// raster backend (tests/render/outline_test.cpp) drawn by OpenGL, and scenes/toon_outline.json
// against the raster backend in every shading, both modes, linear and sRGB, with a translucent
// outline colour: the two mark the same pixels but for a handful on ties of the rule.
#include "gl_test_util.h"

#include "../outline_scenes.h"
#include "../mesa/mesa_test_util.h"

#include <glint/gl.h>
#include <glint/io.h>
#include <glint/raster.h>

#include <gtest/gtest.h>

#include <string>

using namespace glint;
using namespace glint::outline_test;

namespace {

TEST(OutlineGl, SquareRingDepthAndFoldAsWorkedOut) {
  Scene s = orthoScene(32);
  s.objects.push_back(quad(-0.5f, -0.5f, 0.5f, 0.5f, 0.0f));
  EXPECT_EQ(redPixels(renderGl(s)), ring(8, 23, 1));
  s.render.outline->width = 2.0f;
  EXPECT_EQ(redPixels(renderGl(s)), ring(8, 23, 2));

  Scene depth = orthoScene(32);
  depth.objects.push_back(quad(-2.0f, -2.0f, 2.0f, 2.0f, -1.0f));
  depth.objects.push_back(quad(-0.5f, -0.5f, 0.5f, 0.5f, 1.0f));
  EXPECT_EQ(redPixels(renderGl(depth)), ring(8, 23, 1));

  std::set<std::pair<int, int>> column;
  for (int y = 0; y < 32; ++y) column.insert({15, y});
  EXPECT_EQ(redPixels(renderGl(foldScene())), column);

  const RimCheck c = checkRim(renderGl(ballScene()));
  EXPECT_EQ(c.wrong, 0);
  EXPECT_GT(c.band, 180);
}

TEST(OutlineGl, BlendedSurfacesDrawNone) {
  Scene s = orthoScene(32);
  s.objects.push_back(glassQuad());
  EXPECT_TRUE(redPixels(renderGl(s)).empty());
}

TEST(OutlineGl, ToonOutlineSceneAgreesWithRaster) {
  const Scene base = loadScene(GLINT_SOURCE_DIR "/scenes/toon_outline.json");
  int cases = 0;
  for (OutlineMode mode : {OutlineMode::Image, OutlineMode::Object})
    for (Encoding encoding : {Encoding::Linear, Encoding::Srgb})
      for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
        Scene s = gltest::withShading(base, shading);
        s.image.encoding = encoding;
        Outline& o = *s.render.outline;
        o.mode = mode;
        if (mode == OutlineMode::Object) {
          o.width = 1.0f;
          o.threshold = 0.3f;
        }
        if (encoding == Encoding::Srgb) o.color = glm::vec4(0.9f, 0.1f, 0.1f, 0.6f);  // mixed, not replaced
        const Image raster = rasterize(s), gl = renderGl(s);
        const std::string label = std::string(mode == OutlineMode::Image ? "image" : "object") + "_" +
                                  (encoding == Encoding::Srgb ? "srgb" : "linear") + "_" + gltest::shadingName(shading);
        // Off by more than the suite's 3/255: outline pixels one backend marks and the other does
        // not (a tie of the rule, or a visibility tie at a vertex), and toon's band edges.
        const mesa::test::DiffStats d = mesa::test::compareImages(gl, raster, gltest::kTolerance);
        EXPECT_LE(d.over, 6) << label;
        gltest::expectAgree(gl, raster, label, "gl", "raster");
        ++cases;
      }
  EXPECT_EQ(cases, 12);
}

}  // namespace
