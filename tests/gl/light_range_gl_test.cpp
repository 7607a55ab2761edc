// Light ranges (Light::range) in the gl backend's forward programs (the generated rangeWindow()
// per ranged light) against the raster backend, whose windowed lighting
// tests/render/light_culling_test.cpp holds by hand and against itself without culling: 48 ranged
// point and spot lights over spheres and a floor in every shading, with GGX, and with two-sided
// lighting and separate specular.
#include "gl_test_util.h"
#include "../mesa/mesa_test_util.h"
#include "many_lights_scenes.h"

#include <glint/gl.h>
#include <glint/io.h>
#include <glint/raster.h>

#include <gtest/gtest.h>

#include <string>

using namespace glint;

namespace {

TEST(LightRangeGl, ForwardAgreesWithRasterInEveryShading) {
  const std::string ggx = R"({"reflection": "ggx", "base_color": [0.8, 0.6, 0.4], "metallic": 0.3, "roughness": 0.4})";
  int cases = 0;
  for (const char* shading : {"flat", "gouraud", "phong"})
    for (bool pbr : {false, true}) {
      const std::string json = pbr ? glint::testing::manyLights(48, shading, "", false, ggx) : glint::testing::manyLights(48, shading);
      Scene s = parseScene(json, "many.json", ".");
      const Image raster = rasterize(s), gl = renderGl(s);
      // The ranges show: without them the picture is brighter.
      Scene unbounded = s;
      for (Light& l : unbounded.lights) l.range = 0.0f;
      EXPECT_TRUE(raster.rgba != rasterize(unbounded).rgba);
      const mesa::test::DiffStats d = mesa::test::compareImages(gl, raster, gltest::kTolerance);
      EXPECT_LE(d.over, 8) << shading << (pbr ? " GGX" : "") << ": " << d.over << " of " << d.pixels << " pixels over 3/255";
      ++cases;
    }
  std::string json = glint::testing::manyLights(48, "phong");
  const std::string model = R"("light_model": {"ambient": [0.05, 0.05, 0.05]})";
  json.replace(json.find(model), model.size(),
               R"("light_model": {"ambient": [0.05, 0.05, 0.05], "two_side": true, "local_viewer": true, "color_control": "separate_specular"})");
  const Scene s = parseScene(json, "many.json", ".");
  const mesa::test::DiffStats d = mesa::test::compareImages(renderGl(s), rasterize(s), gltest::kTolerance);
  EXPECT_LE(d.over, 8) << "two-sided, separate specular: " << d.over << " pixels over 3/255";
  EXPECT_EQ(cases, 6);
}

}  // namespace
