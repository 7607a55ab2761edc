// Shadow maps in the gl backend (SceneDraw::renderShadowMaps, the generated shadowLookup) against
// the raster backend's, whose shadows tests/render/shadow_map_test.cpp holds to Embree's shadow
// rays: a spot, a point (cube) and a directional light, hard and 3 x 3 PCF, every shading. The
// two render their depth passes apart, so a texel on a tie of the rasterization rules may differ:
// a handful of pixels.
#include "gl_test_util.h"

#include "../mesa/mesa_test_util.h"

#include <glint/gl.h>
#include <glint/io.h>
#include <glint/raster.h>

#include <gtest/gtest.h>

#include <string>

using namespace glint;

namespace {

Scene withLight(const std::string& light, int pcf) {
  Scene s = loadScene(GLINT_SOURCE_DIR "/scenes/shadows.json");
  const Scene one = parseScene(R"({"lights": [)" + light + "]}", "light.json", ".");
  s.lights = one.lights;
  s.render.shadowMap.pcf = pcf;
  return s;
}

TEST(ShadowMapGl, AgreesWithRasterForEveryLightAndShading) {
  const char* const lights[] = {
      R"({"position": [-2.5, 5, 2.5, 1], "frame": "world", "spot_direction": [0.45, -0.9, -0.45], "spot_cutoff": 40, "shadow": true})",
      R"({"position": [0.5, 3.5, 1, 1], "frame": "world", "specular": [1, 1, 1], "shadow": true})",
      R"({"position": [-1, 2, 1, 0], "frame": "world", "specular": [1, 1, 1], "shadow": true})"};
  int cases = 0;
  for (const char* light : lights)
    for (int pcf : {1, 3})
      for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
        Scene s = gltest::withShading(withLight(light, pcf), shading);
        const Image raster = rasterize(s), gl = renderGl(s);
        Scene plain = s;
        plain.render.shadows = Shadows::None;
        // Flat and Gouraud read the map at the vertices (the floor's four are lit): Phong shows them.
        if (shading == Shading::Phong) EXPECT_TRUE(raster.rgba != rasterize(plain).rgba) << "the shadows show";
        const mesa::test::DiffStats d = mesa::test::compareImages(gl, raster, gltest::kTolerance);
        EXPECT_LE(d.over, 8) << light << " pcf " << pcf << " " << gltest::shadingName(shading) << ": " << d.over << " of "
                             << d.pixels << " pixels over 3/255";
        ++cases;
      }
  EXPECT_EQ(cases, 18);
}

TEST(ShadowMapGl, BlendedSurfacesCastNothing) {
  Scene s = loadScene(GLINT_SOURCE_DIR "/scenes/shadows.json");
  for (Object& o : s.objects)
    if (o.name == "ball") {
      o.material.alphaMode = AlphaMode::Blend;
      o.material.diffuse.a = 0.5f;
    }
  Scene plain = s;
  plain.render.shadows = Shadows::None;
  // The ball casts nothing: the floor where its shadow fell is as lit as without shadows, in both.
  const Image gl = renderGl(s), glPlain = renderGl(plain), raster = rasterize(s);
  const int x = 200, y = 180;  // on the floor in the ball's shadow of scenes/shadows.json
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(gl.pixel(x, y)[k], glPlain.pixel(x, y)[k]);
    EXPECT_NEAR(int(raster.pixel(x, y)[k]), int(gl.pixel(x, y)[k]), 1);
  }
}

}  // namespace
