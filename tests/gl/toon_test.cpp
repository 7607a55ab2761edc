// Toon shading in both backends at hand-computed pixels (tests/shading/toon_test.cpp has the
// equation's cases), per vertex and per fragment, bands and two colours; scenes/toon.json is held
// raster against gl by the scene suite (gl_backend_test.cpp) and its exported shaders in every dialect.
#include "gl_test_util.h"

#include <glint/gl.h>
#include <glint/io.h>
#include <glint/raster.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

namespace fs = std::filesystem;
using namespace glint;

namespace {

// A 2 x 2 quad facing the eye at z = -3 over a 64 x 64 image; the light along (0.8, 0, 0.6) in eye
// space, ambient 0.1, so n.L = 0.6 everywhere; infinite viewer: n.h = 0.894427.
Scene toonQuad(const std::string& toon, const std::string& shading) {
  const std::string json = R"({
    "image": {"width": 64, "height": 64},
    "camera": {"eye": [0, 0, 0], "center": [0, 0, -1], "up": [0, 1, 0], "fovy": 60},
    "render": {"shading": ")" + shading + R"("},
    "light_model": {"ambient": [0, 0, 0]},
    "lights": [{"position": [0.8, 0, 0.6, 0], "ambient": [0.1, 0.1, 0.1]}],
    "materials": {"m": {"reflection": "toon", "ambient": [0.2, 0.2, 0.2], "diffuse": [0.6, 0.4, 0.2],
                        "specular": [0.5, 0.5, 0.5], "shininess": 4, "toon": )" + toon + R"(}},
    "objects": [{"material": "m", "shape": {"type": "plane", "size": [2, 2]}, "transform": [{"translate": [0, 0, -3]}]}]
  })";
  return parseScene(json, "toon_quad.json", fs::path(GLINT_SOURCE_DIR));
}

void expectPixel(const Scene& s, const glm::vec3& want, const std::string& what) {
  for (const char* backend : {"raster", "gl"}) {
    const Image image = std::string(backend) == "raster" ? rasterize(s) : renderGl(s);
    const std::uint8_t* p = image.pixel(32, 32);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(int(p[k]), int(toUnorm8(want[k]))) << what << " " << backend << " channel " << k;
  }
}

}  // namespace

TEST(ToonBackends, BandsAndTheSpecularStepByHand) {
  // 0.02 + (2/3) d + 0.5 (0.894427^4 = 0.64 >= 0.5: the highlight on).
  const glm::vec3 want = glm::vec3(0.02f) + (2.0f / 3.0f) * glm::vec3(0.6f, 0.4f, 0.2f) + glm::vec3(0.5f);
  for (const char* shading : {"flat", "gouraud", "phong"}) expectPixel(toonQuad("{}", shading), want, shading);
  // Threshold 0.7: the highlight off.
  const glm::vec3 off = glm::vec3(0.02f) + (2.0f / 3.0f) * glm::vec3(0.6f, 0.4f, 0.2f);
  expectPixel(toonQuad(R"({"specular_threshold": 0.7})", "phong"), off, "no highlight");
}

TEST(ToonBackends, TwoColoursByHand) {
  // n.L = 0.6 >= 0.5: the second colour; >= 0.7 fails: the first. Highlight on in both.
  const std::string upper = R"({"colors": [[0.3, 0.1, 0.1], [0.4, 0.3, 0.1]], "threshold": 0.5})";
  const std::string lower = R"({"colors": [[0.3, 0.1, 0.1], [0.4, 0.3, 0.1]], "threshold": 0.7})";
  for (const char* shading : {"gouraud", "phong"}) {
    expectPixel(toonQuad(upper, shading), glm::vec3(0.02f) + glm::vec3(0.4f, 0.3f, 0.1f) + glm::vec3(0.5f), shading);
    expectPixel(toonQuad(lower, shading), glm::vec3(0.02f) + glm::vec3(0.3f, 0.1f, 0.1f) + glm::vec3(0.5f), shading);
  }
}
