// Real glTF files (tests/data/gltf: two of Khronos' sample models, and three files that
// scripts/make_gltf_samples.py writes in the shape of the samples too large to keep), drawn as a
// user would draw them: each in the raster and gl backends under Phong and Gouraud shading, held
// against each other, and the alpha modes, the file's tangents and the helmet's packed maps
// checked at chosen pixels against values computed here from the files' numbers.
#include "ggx_reference.h"
#include "gl_test_util.h"

#include "../test_util.h"

#include <glint/gl.h>
#include <glint/io.h>
#include <glint/raster.h>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>
#include <tuple>

namespace glint::gltest {
namespace {

namespace fs = std::filesystem;

fs::path sample(const std::string& name) { return fs::path(GLINT_SOURCE_DIR) / "tests" / "data" / "gltf" / name; }

// A scene holding one model: `camera` and `rest` (image, lights, light model) as JSON members.
Scene modelScene(const std::string& file, const std::string& camera, const std::string& rest) {
  return parseScene(R"({"camera": )" + camera + ", " + rest + R"(, "objects": [{"shape": {"type": "mesh", "path": ")" +
                        sample(file).string() + R"("}}]})",
                    "scene.json", fs::path(GLINT_SOURCE_DIR));
}

void expectRgb(const Image& img, int x, int y, const D3& want, const char* what, double tolerance = 1.0) {
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(double(img.pixel(x, y)[k]), std::clamp(want[std::size_t(k)], 0.0, 1.0) * 255, tolerance)
        << what << " channel " << k << " at " << x << ", " << y;
}

struct SampleCase {
  const char* file;
  const char* camera;
};

// Every sample in both backends, Phong (the maps drawn) and Gouraud, with two lights.
TEST(GltfSamples, BothBackendsAgreeOnEverySample) {
  const std::string lit = R"("image": {"width": 160, "height": 120, "background": [0.1, 0.1, 0.1, 1]},
      "light_model": {"ambient": [0.2, 0.2, 0.2]},
      "lights": [{"frame": "world", "position": [-3, 4, 5, 1], "diffuse": [1, 1, 1], "intensity": 30},
                 {"frame": "world", "position": [0.5, -0.2, 1, 0], "diffuse": [0.5, 0.6, 0.8]}])";
  const SampleCase cases[] = {
      {"BoxTextured.gltf", R"({"eye": [2, 1.6, 2.6], "center": [0, 0, 0], "fovy": 45})"},
      {"BoxVertexColors.gltf", R"({"eye": [2.5, 2, 3], "center": [0.5, 0.5, 0.5], "fovy": 45})"},
      {"generated/alpha_modes.gltf", R"({"eye": [0, 0.5, 5], "center": [0, 0, 0], "fovy": 50})"},
      {"generated/normal_mapped.gltf", R"({"eye": [0.5, 0.4, 3], "center": [0, 0, 0], "fovy": 50})"},
      {"generated/helmet_like.gltf", R"({"eye": [0.3, 0.2, 3], "center": [0, 0, 0], "fovy": 50})"},
  };
  for (const SampleCase& c : cases)
    for (const char* shading : {"phong", "gouraud"}) {
      const Scene scene = modelScene(c.file, c.camera, lit + R"(, "render": {"shading": ")" + shading + R"("})");
      ASSERT_FALSE(scene.objects.empty()) << c.file;
      const std::string label = std::string(c.file) + " " + shading;
      expectAgree(renderGl(scene), rasterize(scene), label, "gl", "raster");
    }
}

// alpha_modes.gltf, ambient light only (a = 1, no lights, linear output): each quad shows its base
// colour C as lit, C x a x ao. OPAQUE drops the factor's alpha 0.3: (0.8, 0.2, 0.2). MASK keeps
// the texture's right half (alpha 192/255 >= 0.5; white texels, C = (0.2, 0.8, 0.2)) and discards
// its left half (64/255), which shows the background. BLEND is C alpha 0.5 over the background
// 0.1: 0.5 C + 0.05 = (0.15, 0.15, 0.45).
TEST(GltfSamples, AlphaModesAtHandComputedPixels) {
  const std::string rest = R"("image": {"width": 96, "height": 32, "background": [0.1, 0.1, 0.1, 1], "encoding": "linear"},
      "light_model": {"ambient": [1, 1, 1]}, "lights": [])";
  const std::string camera = R"({"projection": "orthographic", "left": -3, "right": 3, "bottom": -1, "top": 1, "eye": [0, 0, 3]})";
  for (const char* shading : {"phong", "gouraud"}) {
    const Scene scene = modelScene("generated/alpha_modes.gltf", camera, rest + R"(, "render": {"shading": ")" + shading + R"("})");
    const Image raster = rasterize(scene), gl = renderGl(scene);
    for (const Image* img : {&raster, &gl}) {
      const std::string what = std::string(img == &raster ? "raster " : "gl ") + shading;
      expectRgb(*img, 16, 16, {0.8, 0.2, 0.2}, (what + " opaque").c_str());
      expectRgb(*img, 40, 16, {0.1, 0.1, 0.1}, (what + " mask, discarded half").c_str());
      expectRgb(*img, 56, 16, {0.2, 0.8, 0.2}, (what + " mask, kept half").c_str());
      expectRgb(*img, 80, 16, {0.15, 0.15, 0.45}, (what + " blend").c_str());
    }
  }
  // Written sRGB, blending mixes the encoded values as GL's framebuffer holds them (no
  // GL_FRAMEBUFFER_SRGB): 0.5 encode(C) + 0.5 encode(0.1), in both backends.
  std::string srgb = rest;
  srgb.replace(srgb.find("\"linear\""), 8, "\"srgb\"");
  const Scene scene = modelScene("generated/alpha_modes.gltf", camera, srgb);
  const double bg = srgbEncode(0.1);
  const D3 want = {0.5 * srgbEncode(0.2) + 0.5 * bg, 0.5 * srgbEncode(0.2) + 0.5 * bg, 0.5 * srgbEncode(0.8) + 0.5 * bg};
  expectRgb(rasterize(scene), 80, 16, want, "raster srgb blend");
  expectRgb(renderGl(scene), 80, 16, want, "gl srgb blend");
}

// normal_mapped.gltf ships tangents along -x (w = -1, so the bitangent is still +y). Its texture's
// left half leans +X in tangent space, which those tangents make world -x; the right half leans
// world +x. b = normalize(2 texel / 255 - 1) of the texels (204, 128, 230) and (51, 128, 230). Lit
// by a directional light from (0.6, 0, 0.8): C 0.7, metallic 0, roughness 0.6 (the file's).
TEST(GltfSamples, NormalMapUsesTheFilesTangents) {
  const D3 l = {0.6, 0, 0.8};
  const std::string rest = R"("image": {"width": 64, "height": 64, "background": [0, 0, 0, 1], "encoding": "linear"},
      "render": {"shading": "phong"}, "light_model": {"ambient": [0, 0, 0]},
      "lights": [{"position": [0.6, 0, 0.8, 0], "diffuse": [1, 1, 1], "intensity": 2}])";
  const std::string camera = R"({"projection": "orthographic", "left": -1, "right": 1, "bottom": -1, "top": 1, "eye": [0, 0, 3]})";
  const Scene scene = modelScene("generated/normal_mapped.gltf", camera, rest);
  ASSERT_TRUE(scene.objects.at(0).mesh->hasTangents());
  EXPECT_EQ(scene.objects[0].mesh->tangents[0], glm::vec4(-1, 0, 0, -1));
  auto texelNormal = [](double r, double g, double b) { return normalize({2 * r / 255 - 1, 2 * g / 255 - 1, 2 * b / 255 - 1}); };
  const D3 left = texelNormal(204, 128, 230), right = texelNormal(51, 128, 230);
  const D3 leftWorld = {-left[0], left[1], left[2]}, rightWorld = {-right[0], right[1], right[2]};
  const Image raster = rasterize(scene), gl = renderGl(scene);
  for (const auto& [x, n] : {std::pair{16, leftWorld}, std::pair{48, rightWorld}}) {
    const double px = -1 + (x + 0.5) / 32, py = 1 - 20.5 / 32;
    const D3 v = normalize({-px, -py, 3});
    const D3 want = ggxReference(n, v, l, {2, 2, 2}, {0.7, 0.7, 0.7}, 0, 0.6, 0, 1);
    expectRgb(raster, x, 20, want, "raster");
    expectRgb(gl, x, 20, want, "gl");
  }
  // The light is on the +x side: the half leaning +x is the brighter.
  EXPECT_GT(raster.pixel(48, 20)[0], raster.pixel(16, 20)[0] + 40);
}

// helmet_like.gltf with ambient 1 and no lights, written sRGB (a GGX scene's default): each pixel
// is encode(emissive x texel + C x ao). C is the base texel (200, 160, 120) decoded from sRGB to 8
// bits once (as the loader stores it); the packed texture's R is the occlusion: 255 on the left,
// 128 on the right (ao 128/255); the emissive texel (255, 128, 0) decoded likewise, in the top-left
// quarter only. Metallic and roughness do not enter the ambient term.
TEST(GltfSamples, HelmetLikePackedMapsAtHandComputedPixels) {
  const std::string rest = R"("image": {"width": 64, "height": 64, "background": [0, 0, 0, 1]},
      "render": {"shading": "phong"}, "light_model": {"ambient": [1, 1, 1]}, "lights": [])";
  const std::string camera = R"({"projection": "orthographic", "left": -1, "right": 1, "bottom": -1, "top": 1, "eye": [0, 0, 3]})";
  const Scene scene = modelScene("generated/helmet_like.gltf", camera, rest);
  ASSERT_EQ(scene.image.encoding, Encoding::Srgb);
  auto linear8 = [](double s) { return std::round(srgbDecode(s / 255) * 255) / 255; };
  const D3 c = {linear8(200), linear8(160), linear8(120)};
  const D3 e = {linear8(255), linear8(128), linear8(0)};
  const double ao = 128.0 / 255;
  auto encoded = [](D3 v) {
    for (double& x : v) x = srgbEncode(std::clamp(x, 0.0, 1.0));
    return v;
  };
  const Image raster = rasterize(scene), gl = renderGl(scene);
  for (const Image* img : {&raster, &gl}) {
    const char* what = img == &raster ? "raster" : "gl";
    expectRgb(*img, 12, 12, encoded({e[0] + c[0], e[1] + c[1], e[2] + c[2]}), what);  // emissive, unoccluded
    expectRgb(*img, 12, 52, encoded(c), what);                                           // unoccluded
    expectRgb(*img, 52, 52, encoded({c[0] * ao, c[1] * ao, c[2] * ao}), what);           // half occluded
  }
}

// glTF models under the GGX mapping are shaded per fragment unless the file names a shading; the
// Blinn-Phong mapping keeps GL's default (Gouraud).
TEST(GltfSamples, GgxMappingShadesPhongByDefault) {
  auto shadingOf = [](const std::string& extra) {
    const Scene s = parseScene(R"({)" + extra + R"("objects": [{"shape": {"type": "mesh", "path": ")" + sample("BoxTextured.gltf").string() +
                                   R"("}}, {"shape": {"type": "sphere"}}]})",
                               "scene.json", fs::path(GLINT_SOURCE_DIR));
    return std::pair{s.objects.at(0).shading.value_or(s.render.shading), s.objects.at(1).shading.value_or(s.render.shading)};
  };
  EXPECT_EQ(shadingOf(""), std::pair(Shading::Phong, Shading::Gouraud));
  EXPECT_EQ(shadingOf(R"("render": {"shading": "gouraud"}, )"), std::pair(Shading::Gouraud, Shading::Gouraud));
  EXPECT_EQ(shadingOf(R"("gltf": {"materials": "blinn-phong"}, )"), std::pair(Shading::Gouraud, Shading::Gouraud));
}

// KHR_materials_unlit on BoxTextured's material, beside a GGX sphere (out of view): the scene is
// written sRGB and the box shows its texture as the file stores it, decoded once and encoded again,
// so its pixels are those of the legacy mapping alone (raw texels, linear output), within the
// 8-bit decode's rounding.
TEST(GltfSamples, UnlitTextureIsNotEncodedTwice) {
  nlohmann::json g = nlohmann::json::parse(std::ifstream(sample("BoxTextured.gltf")));
  g["extensionsUsed"] = {"KHR_materials_unlit"};
  g["materials"][0]["extensions"] = {{"KHR_materials_unlit", nlohmann::json::object()}};
  const fs::path dir = ::glint::testing::freshDir();
  std::ofstream(dir / "unlit.gltf") << g.dump();
  auto scene = [&](bool legacy) {
    return parseScene(R"({"image": {"width": 64, "height": 64}, "gltf": {"materials": ")" + std::string(legacy ? "blinn-phong" : "ggx") +
                          R"("}, "camera": {"eye": [0, 0, 4], "fovy": 40}, "render": {"shading": "phong"},
        "objects": [{"shape": {"type": "mesh", "path": "unlit.gltf"}})" +
                          std::string(legacy ? "" : R"(, {"shape": {"type": "sphere", "center": [0, 0, -30]}, "material": {"reflection": "ggx"}})") +
                          "]}",
                      "scene.json", dir);
  };
  const Scene ggx = scene(false), legacy = scene(true);
  ASSERT_EQ(ggx.image.encoding, Encoding::Srgb);
  ASSERT_EQ(legacy.image.encoding, Encoding::Linear);
  for (const auto& [a, b, what] : {std::tuple{rasterize(ggx), rasterize(legacy), "raster"}, std::tuple{renderGl(ggx), renderGl(legacy), "gl"}}) {
    // Where the logo's colours meet, filtering mixes decoded texels rather than encoded ones and
    // may differ much; inside its regions the two agree. Encoded twice, every coloured pixel would
    // be far brighter (the green (90, 138, 47) as (166, 194, 120)).
    int close = 0, total = 0;
    for (int y = 16; y < 48; ++y)
      for (int x = 16; x < 48; ++x) {
        int worst = 0;
        for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(int(a.pixel(x, y)[k]) - int(b.pixel(x, y)[k])));
        close += worst <= 3;
        ++total;
      }
    EXPECT_GE(double(close) / total, 0.8) << what << ": " << close << " of " << total << " pixels within 3/255";
    EXPECT_GT(int(a.pixel(32, 32)[0]) + a.pixel(32, 32)[1] + a.pixel(32, 32)[2], 0) << what;  // the box is there
  }
}

}  // namespace
}  // namespace glint::gltest
