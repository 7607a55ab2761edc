// Material::emissionTexture ("emission_texture", glTF's emissiveTexture) in the raster and gl
// backends: the emission leaves the lit colour and comes back after texturing as the linear texel
// times the emission, checked at hand-computed pixels in both backends, for the GL terms and GGX,
// and through `glint shaders`' exported programs; the scene keys' errors.
#include "exported_program.h"
#include "gl_test_util.h"

#include "gl/egl_context.h"

#include "../test_util.h"

#include <glint/error.h>
#include <glint/gl.h>
#include <glint/io.h>
#include <glint/raster.h>

#include <gtest/gtest.h>

#include <array>
#include <string>

namespace glint::gltest {
namespace {

namespace fs = std::filesystem;

// A 2x2 RGBA image as the PNG shows it: top-left white, top-right sRGB grey 128, bottom-left red,
// bottom-right black. sRGB 128 decodes to ((128 / 255 + 0.055) / 1.055)^2.4 = 0.215861, stored
// as round(0.215861 * 255) = 55.
fs::path writeQuad(const fs::path& dir) {
  Image img(2, 2);
  const std::uint8_t px[4][4] = {{255, 255, 255, 255}, {128, 128, 128, 255}, {255, 0, 0, 255}, {0, 0, 0, 255}};
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k) img.pixel(i % 2, i / 2)[k] = px[i][k];
  writePng(dir / "quad.png", img);
  return dir / "quad.png";
}

// A plane filling an orthographic view, the quad's texels nearest-sampled, one per image quadrant.
std::string planeScene(const std::string& material, const std::string& lights) {
  return R"({"image": {"width": 64, "height": 64, "background": [0, 0, 0, 1]},
    "camera": {"projection": "orthographic", "left": -1, "right": 1, "bottom": -1, "top": 1, "eye": [0, 0, 3]},
    "light_model": {"ambient": [0, 0, 0]},
    "lights": )" + lights + R"(,
    "objects": [{"shape": {"type": "plane", "size": [2, 2]}, "material": )" + material + "}]}";
}

void expectPixel(const Image& img, int x, int y, std::array<int, 3> want, const char* what) {
  const std::uint8_t* p = img.pixel(x, y);
  EXPECT_EQ(int(p[0]), want[0]) << what << " at " << x << ", " << y;
  EXPECT_EQ(int(p[1]), want[1]) << what << " at " << x << ", " << y;
  EXPECT_EQ(int(p[2]), want[2]) << what << " at " << x << ", " << y;
}

// GL terms: lit colour = 0.3 (light) x 0.5 (diffuse) = 0.15 with the emission (1, 0.5, 0.25) left
// out, then + texel x emission, clamped:
//   white: (1.15 -> 1, 0.65, 0.4)              -> 255, 165.75 -> 166, 102
//   grey:  0.15 + 55/255 x (1, 0.5, 0.25)       -> 93.25 -> 93, 65.75 -> 66, 52.0 -> 52
//   red:   (1.15 -> 1, 0.15, 0.15)              -> 255, 38.25 -> 38, 38
//   black: 0.15                                 -> 38, 38, 38
TEST(EmissionTexture, HandCheckedPixelsInBothBackends) {
  const fs::path dir = ::glint::testing::freshDir();
  writeQuad(dir);
  const Scene scene = parseScene(planeScene(R"({"diffuse": [0.5, 0.5, 0.5], "emission": [1, 0.5, 0.25],
      "emission_texture": {"path": "quad.png", "filter": "nearest", "mag_filter": "nearest"}})",
                                            R"([{"position": [0, 0, 1, 0], "diffuse": [0.3, 0.3, 0.3]}])"),
                                 "scene.json", dir);
  ASSERT_TRUE(scene.objects.at(0).material.emissionTexture.has_value());
  // Decoded to linear when loaded: row 0 is the picture's bottom (red, black), row 1 its top.
  const std::vector<std::uint8_t>& texels = scene.objects[0].material.emissionTexture->image->levels[0].rgba;
  EXPECT_EQ(int(texels[0]), 255);  // red
  EXPECT_EQ(int(texels[8]), 255);  // white
  EXPECT_EQ(int(texels[12]), 55);  // sRGB 128
  const Image raster = rasterize(scene), gl = renderGl(scene);
  for (const auto* img : {&raster, &gl}) {
    const char* what = img == &raster ? "raster" : "gl";
    expectPixel(*img, 16, 16, {255, 166, 102}, what);
    expectPixel(*img, 48, 16, {93, 66, 52}, what);
    expectPixel(*img, 16, 48, {255, 38, 38}, what);
    expectPixel(*img, 48, 48, {38, 38, 38}, what);
  }
  expectAgree(gl, raster, "emission_texture_gl_terms", "gl", "raster");
  // glint shaders' programs and uniforms.json draw the same (unit 1, emissionFactor per run).
  // Every dialect: GLSL 330, ES 3.00 and ES 1.00 (texture2D).
  for (GlslVersion v : {GlslVersion::Glsl330, GlslVersion::Essl300, GlslVersion::Essl100}) {
    const fs::path exported = dir / ("exported" + std::to_string(int(v)));
    writeShaderFiles(exportShaders(scene, v), exported);
    const gl::Api api = v == GlslVersion::Glsl330 ? gl::Api::GlCore33 : v == GlslVersion::Essl300 ? gl::Api::Gles3 : gl::Api::Gles2;
    gl::EglContext context(api);
    expectAgree(renderExported(exported, scene, api, true), gl, "emission_texture_exported_" + std::to_string(int(v)),
                "exported", "gl");
  }
}

// GGX with no light and no ambient: only the emissive, all of it from the texture (the material's
// emissive is not added a second time): texel x (1, 0.6, 0.2):
//   white -> 255, 153, 51;  grey 55/255 -> 55, 33.0 -> 33, 11.0 -> 11;  red -> 255, 0, 0;  black -> 0.
TEST(EmissionTexture, GgxEmissiveComesFromTheTextureOnly) {
  const fs::path dir = ::glint::testing::freshDir();
  writeQuad(dir);
  Scene scene = parseScene(planeScene(R"({"reflection": "ggx", "base_color": [0.5, 0.5, 0.5], "emissive": [1, 0.6, 0.2],
      "emission_texture": {"path": "quad.png", "filter": "nearest", "mag_filter": "nearest"}})",
                                      "[]"),
                           "scene.json", dir);
  scene.image.encoding = Encoding::Linear;  // GGX scenes default to sRGB
  const Image raster = rasterize(scene), gl = renderGl(scene);
  for (const auto* img : {&raster, &gl}) {
    const char* what = img == &raster ? "raster" : "gl";
    expectPixel(*img, 16, 16, {255, 153, 51}, what);
    expectPixel(*img, 48, 16, {55, 33, 11}, what);
    expectPixel(*img, 16, 48, {255, 0, 0}, what);
    expectPixel(*img, 48, 48, {0, 0, 0}, what);
  }
  // Mipmapped and bilinear, under a light: the backends agree.
  scene = parseScene(planeScene(R"({"reflection": "ggx", "base_color": [0.5, 0.5, 0.5], "emissive": [1, 0.6, 0.2],
      "emission_texture": "quad.png", "texture": "quad.png"})",
                                R"([{"position": [0, 0, 1, 0], "intensity": 2}])"),
                     "scene.json", dir);
  expectAgree(renderGl(scene), rasterize(scene), "emission_texture_ggx_filtered", "gl", "raster");
}

TEST(EmissionTexture, SceneKeyErrorsNameTheField) {
  const fs::path dir = ::glint::testing::freshDir();
  writeQuad(dir);
  auto error = [&](const std::string& json) {
    try {
      parseScene(json, "scene.json", dir);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error(R"({"objects": [{"shape": {"type": "plane"}, "material": {"emission_texture": {"path": "quad.png", "env": "decal"}}}]})")
                .find("scene.json: /objects/0/material/emission_texture/env: an emission texture is added, it has no env"),
            std::string::npos);
  EXPECT_NE(error(R"({"objects": [{"shape": {"type": "plane"}, "material": {"emission_texture": {"path": "quad.png",
                "transform": [{"scale": [2, 2, 1]}]}}}]})")
                .find("scene.json: /objects/0/material/emission_texture/transform: an emission texture is sampled where"),
            std::string::npos);
  EXPECT_NE(error(R"({"objects": [{"shape": {"type": "plane"}, "material": {"emission_texture": "missing.png"}}]})")
                .find("scene.json: /objects/0/material/emission_texture"),
            std::string::npos);
  EXPECT_NE(error(R"({"objects": [{"shape": {"type": "plane"}, "back_material": {"emission_texture": "quad.png"}}]})")
                .find("scene.json: /objects/0/back_material: a back material cannot have a texture, emission_texture or material map"),
            std::string::npos);
}

}  // namespace
}  // namespace glint::gltest
