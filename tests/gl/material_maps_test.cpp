// GGX material maps (Material::metallicRoughnessTexture, normalTexture, occlusionTexture, and
// `texture` as the base colour map) under Phong shading, in the raster and gl backends: pixels
// checked against values computed here in double precision from the formulas of the issue
// (Cook-Torrance with GGX D, Smith-Schlick G, Schlick F; glTF's map conventions), written out
// independently of src/shading; the scene keys and their errors; tangents from the plane's texture
// coordinates; Gouraud ignoring the maps.
#include "ggx_reference.h"
#include "gl_test_util.h"

#include "../test_util.h"

#include <glint/error.h>
#include <glint/gl.h>
#include <glint/io.h>
#include <glint/raster.h>
#include <glint/shapes.h>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>

namespace glint::gltest {
namespace {

namespace fs = std::filesystem;

// A 2x2 image of one colour.
void writeFlat(const fs::path& file, std::array<int, 4> rgba) {
  Image img(2, 2);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 2; ++x)
      for (int k = 0; k < 4; ++k) img.pixel(x, y)[k] = std::uint8_t(rgba[std::size_t(k)]);
  writePng(file, img);
}

// A 2x2 plane filling a 64x64 orthographic view from (0, 0, 3), linear output.
std::string planeScene(const std::string& material, const std::string& lights, const std::string& ambient,
                       const std::string& shading = "phong") {
  return R"({"image": {"width": 64, "height": 64, "background": [0, 0, 0, 1], "encoding": "linear"},
    "camera": {"projection": "orthographic", "left": -1, "right": 1, "bottom": -1, "top": 1, "eye": [0, 0, 3]},
    "render": {"shading": ")" + shading + R"("},
    "light_model": {"ambient": )" + ambient + R"(},
    "lights": )" + lights + R"(,
    "objects": [{"shape": {"type": "plane", "size": [2, 2]}, "material": )" + material + "}]}";
}

// The eye-space position of pixel (x, y)'s centre on the plane, and the unit vector to the eye.
D3 viewAt(int x, int y) {
  const double px = -1 + (x + 0.5) * 2 / 64, py = 1 - (y + 0.5) * 2 / 64;
  return normalize({-px, -py, 3});
}

void expectNear(const Image& img, int x, int y, const D3& want, const char* what) {
  for (int k = 0; k < 3; ++k) {
    const double w = std::clamp(want[std::size_t(k)], 0.0, 1.0) * 255;
    EXPECT_NEAR(double(img.pixel(x, y)[k]), w, 1.0) << what << " channel " << k << " at " << x << ", " << y;
  }
}

// Occlusion: no lights, so each pixel is a * C * ao with ao = 1 + strength (R - 1):
// R = 128/255, strength 0.5 -> 0.750980; C = (0.8, 0.6, 0.4), a = 1 -> 153.2, 114.9, 76.6.
TEST(MaterialMaps, OcclusionScalesTheAmbientTerm) {
  const fs::path dir = ::glint::testing::freshDir();
  writeFlat(dir / "occ.png", {128, 0, 0, 255});
  const Scene scene = parseScene(planeScene(R"({"reflection": "ggx", "base_color": [0.8, 0.6, 0.4], "occlusion_strength": 0.5,
      "occlusion_texture": "occ.png"})", "[]", "[1, 1, 1]"), "scene.json", dir);
  const Image raster = rasterize(scene), gl = renderGl(scene);
  for (const Image* img : {&raster, &gl}) {
    const char* what = img == &raster ? "raster" : "gl";
    EXPECT_EQ(int(img->pixel(20, 40)[0]), 153) << what;
    EXPECT_EQ(int(img->pixel(20, 40)[1]), 115) << what;
    EXPECT_EQ(int(img->pixel(20, 40)[2]), 77) << what;
  }
}

// Metallic-roughness: factors metallic 1, roughness 1 scaled by the texel (R 0, G 128, B 64):
// metallic 64/255, roughness 128/255; one white directional light from (0.6, 0, 0.8).
TEST(MaterialMaps, MetallicRoughnessScaleTheFactors) {
  const fs::path dir = ::glint::testing::freshDir();
  writeFlat(dir / "mr.png", {0, 128, 64, 255});
  const Scene scene = parseScene(planeScene(R"({"reflection": "ggx", "base_color": [0.9, 0.5, 0.2], "metallic": 1, "roughness": 1,
      "metallic_roughness_texture": "mr.png"})", R"([{"position": [0.6, 0, 0.8, 0], "diffuse": [1, 1, 1], "intensity": 2}])", "[0, 0, 0]"),
                                 "scene.json", dir);
  const Image raster = rasterize(scene), gl = renderGl(scene);
  for (int x : {10, 32, 50})
    for (int y : {12, 44}) {
      const D3 want = ggxReference({0, 0, 1}, viewAt(x, y), {0.6, 0, 0.8}, {2, 2, 2}, {0.9, 0.5, 0.2}, 64.0 / 255, 128.0 / 255, 0, 1);
      expectNear(raster, x, y, want, "raster");
      expectNear(gl, x, y, want, "gl");
    }
}

// The normal map: texel (204, 77, 230) is b = 2 texel / 255 - 1 = (0.6, -0.396, 0.804) before
// normalizing, in the plane's frame T = +x (s), B = +y (t), N = +z; so the normal leans right and
// down. A light from the lower right lights it more than the plane's own normal would, one from
// the upper left less: this pins the tangent's direction and the bitangent's sign.
TEST(MaterialMaps, NormalMapTiltsTheNormalInTheTangentFrame) {
  const fs::path dir = ::glint::testing::freshDir();
  writeFlat(dir / "normal.png", {204, 77, 230, 255});
  const D3 b = normalize({2 * 204.0 / 255 - 1, 2 * 77.0 / 255 - 1, 2 * 230.0 / 255 - 1});
  for (const D3 l : {normalize({0.5, -0.5, 0.7}), normalize({-0.5, 0.5, 0.7})}) {
    char light[160];
    std::snprintf(light, sizeof light, R"([{"position": [%.17g, %.17g, %.17g, 0], "diffuse": [1, 1, 1], "intensity": 1.5}])", l[0], l[1], l[2]);
    const Scene scene = parseScene(planeScene(R"({"reflection": "ggx", "base_color": [0.7, 0.7, 0.7], "metallic": 0, "roughness": 0.6,
        "normal_texture": "normal.png"})", light, "[0, 0, 0]"), "scene.json", dir);
    ASSERT_TRUE(scene.objects.at(0).mesh->hasTangents());
    const Image raster = rasterize(scene), gl = renderGl(scene);
    for (int x : {16, 48})
      for (int y : {16, 48}) {
        const D3 want = ggxReference(b, viewAt(x, y), l, {1.5, 1.5, 1.5}, {0.7, 0.7, 0.7}, 0, 0.6, 0, 1);
        expectNear(raster, x, y, want, "raster");
        expectNear(gl, x, y, want, "gl");
      }
  }
}

// normal_scale scales the map's x and y: scale 0 leaves the plane's own normal.
TEST(MaterialMaps, NormalScaleZeroIsTheSurfaceNormal) {
  const fs::path dir = ::glint::testing::freshDir();
  writeFlat(dir / "normal.png", {204, 77, 230, 255});
  const Scene scene = parseScene(planeScene(R"({"reflection": "ggx", "base_color": [0.7, 0.7, 0.7], "roughness": 0.6, "normal_scale": 0,
      "normal_texture": "normal.png"})", R"([{"position": [0.6, 0, 0.8, 0], "diffuse": [1, 1, 1]}])", "[0, 0, 0]"), "scene.json", dir);
  const Image raster = rasterize(scene), gl = renderGl(scene);
  const D3 want = ggxReference({0, 0, 1}, viewAt(40, 24), {0.6, 0, 0.8}, {1, 1, 1}, {0.7, 0.7, 0.7}, 0, 0.6, 0, 1);
  expectNear(raster, 40, 24, want, "raster");
  expectNear(gl, 40, 24, want, "gl");
}

// Under GGX with Phong shading the texture is the base colour map: C = base_color x texel, lit
// (here 0.5 x (200, 100, 50)/255 with the ambient 1 only: 100, 50, 25), not the lit colour
// modulated afterwards; a light shows the difference (the specular is not tinted by the texel).
TEST(MaterialMaps, BaseColourMapIsALightingInput) {
  const fs::path dir = ::glint::testing::freshDir();
  writeFlat(dir / "base.png", {200, 100, 50, 255});
  const std::string material = R"({"reflection": "ggx", "base_color": [0.5, 0.5, 0.5], "roughness": 0.3, "texture": "base.png"})";
  const Scene ambientOnly = parseScene(planeScene(material, "[]", "[1, 1, 1]"), "scene.json", dir);
  for (const Image& img : {rasterize(ambientOnly), renderGl(ambientOnly)}) {
    EXPECT_EQ(int(img.pixel(32, 32)[0]), 100);
    EXPECT_EQ(int(img.pixel(32, 32)[1]), 50);
    EXPECT_EQ(int(img.pixel(32, 32)[2]), 25);
  }
  const Scene lit = parseScene(planeScene(material, R"([{"position": [0, 0, 1, 0], "diffuse": [1, 1, 1], "intensity": 3}])", "[0, 0, 0]"),
                               "scene.json", dir);
  const D3 c = {0.5 * 200 / 255, 0.5 * 100 / 255, 0.5 * 50 / 255};
  const Image raster = rasterize(lit), gl = renderGl(lit);
  for (int x : {8, 31, 56}) {
    const D3 want = ggxReference({0, 0, 1}, viewAt(x, 30), {0, 0, 1}, {3, 3, 3}, c, 0, 0.3, 0, 1);
    expectNear(raster, x, 30, want, "raster");
    expectNear(gl, x, 30, want, "gl");
  }
}

// Gouraud lights each vertex: the maps are not read, the texture stage modulates the lit colour.
TEST(MaterialMaps, GouraudIgnoresTheMaps) {
  const fs::path dir = ::glint::testing::freshDir();
  writeFlat(dir / "occ.png", {0, 0, 0, 255});
  writeFlat(dir / "base.png", {255, 128, 0, 255});
  const Scene scene = parseScene(planeScene(R"({"reflection": "ggx", "base_color": [0.8, 0.8, 0.8], "texture": "base.png",
      "occlusion_texture": "occ.png"})", "[]", "[1, 1, 1]", "gouraud"), "scene.json", dir);
  // 0.8 (ambient x C x ao 1) x texel (1, 128/255, 0): 204, 102.4, 0.
  for (const Image& img : {rasterize(scene), renderGl(scene)}) {
    EXPECT_EQ(int(img.pixel(32, 32)[0]), 204);
    EXPECT_EQ(int(img.pixel(32, 32)[1]), 102);
    EXPECT_EQ(int(img.pixel(32, 32)[2]), 0);
  }
}

TEST(MaterialMaps, SceneKeyErrors) {
  const fs::path dir = ::glint::testing::freshDir();
  writeFlat(dir / "n.png", {128, 128, 255, 255});
  auto error = [&](const std::string& material) {
    try {
      parseScene(planeScene(material, "[]", "[0, 0, 0]"), "scene.json", dir);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error(R"({"normal_texture": {"path": "n.png", "env": "modulate"}})").find("/objects/0/material/normal_texture/env"),
            std::string::npos);
  EXPECT_NE(error(R"({"occlusion_texture": {"path": "n.png", "transform": [{"scale": [2, 2, 1]}]}})").find("give the transform to \"texture\""),
            std::string::npos);
  EXPECT_NE(error(R"({"metallic_roughness_texture": "missing.png"})").find("/objects/0/material/metallic_roughness_texture"),
            std::string::npos);
  EXPECT_NE(error(R"({"occlusion_strength": 2})").find("/objects/0/material/occlusion_strength"), std::string::npos);
  EXPECT_NE(error(R"({"pbr": {"normal_scale": 1}, "metallic": 0})").find("either here or on the material"), std::string::npos);
}

// generateTangents on the plane: T = +x (increasing s), w = +1 (w N x T = +y, increasing t); on a
// mirrored copy (s = 1 - s) T = -x and w = -1, so the bitangent still points along +t.
TEST(MaterialMaps, GeneratedTangentsFollowTheTextureCoordinates) {
  Mesh plane = makePlane(glm::vec2(2.0f), 2);
  ASSERT_TRUE(plane.hasTexcoords());
  generateTangents(plane);
  ASSERT_TRUE(plane.hasTangents());
  for (const glm::vec4& t : plane.tangents) {
    EXPECT_NEAR(t.x, 1.0f, 1e-6f);
    EXPECT_NEAR(t.y, 0.0f, 1e-6f);
    EXPECT_NEAR(t.z, 0.0f, 1e-6f);
    EXPECT_EQ(t.w, 1.0f);
  }
  for (glm::vec2& st : plane.texcoords) st.x = 1.0f - st.x;
  generateTangents(plane);
  for (const glm::vec4& t : plane.tangents) {
    EXPECT_NEAR(t.x, -1.0f, 1e-6f);
    EXPECT_EQ(t.w, -1.0f);
  }
}

}  // namespace
}  // namespace glint::gltest
