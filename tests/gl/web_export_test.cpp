// `glint export-web` in a real browser: the page headless Chromium draws (WebGL 2 on SwiftShader,
// no GPU needed) against `glint render --backend gl` of the same scene. Skipped without chromium
// (Debian: apt-get install chromium).
#include "../test_util.h"

#include <glint/compare.h>
#include <glint/gl.h>
#include <glint/texture.h>
#include <glint/io.h>

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <memory>
#include <cstdlib>

namespace glint {
namespace {

namespace fs = std::filesystem;
using ::glint::testing::readFile;
using ::glint::testing::shellQuote;

std::string chromium() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"})
    if (fs::exists(p)) return p;
  return "";
}

::glint::testing::CommandResult run(const fs::path& work, const std::string& command) {
  return ::glint::testing::runShell("cd " + shellQuote(work.string()) + " && " + command, work / "out.txt", work / "err.txt");
}

// The flags that give headless Chromium WebGL 2 without a GPU: ANGLE on SwiftShader (which
// Chromium only allows for WebGL with --enable-unsafe-swiftshader); --no-sandbox because tests
// may run as root; a device scale factor of 1 so that one CSS pixel is one screenshot pixel.
std::string screenshotCommand(const std::string& browser, const fs::path& profile, const fs::path& page, const fs::path& png,
                              int width, int height) {
  return "timeout 60 " + shellQuote(browser) +
         " --headless=new --no-sandbox --disable-gpu --use-angle=swiftshader --enable-unsafe-swiftshader"
         " --force-device-scale-factor=1 --hide-scrollbars --no-first-run --disable-extensions"
         " --user-data-dir=" + shellQuote(profile.string()) + " --window-size=" + std::to_string(width) + "," +
         std::to_string(height) + " --screenshot=" + shellQuote(png.string()) + " " + shellQuote("file://" + page.string());
}

// The top-left w x h of an image, made opaque (a screenshot may carry an alpha channel or none).
Image crop(const Image& in, int w, int h) {
  Image out;
  out.width = w;
  out.height = h;
  out.rgba.resize(std::size_t(w) * std::size_t(h) * 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < 4; ++k)
        out.rgba[(std::size_t(y) * std::size_t(w) + std::size_t(x)) * 4 + std::size_t(k)] =
            k == 3 ? 255 : in.rgba[(std::size_t(y) * std::size_t(in.width) + std::size_t(x)) * 4 + std::size_t(k)];
  return out;
}

struct WebCase {
  const char* name;
  const char* scene;  // JSON text, or a scene file of the source tree when it starts with "scenes/"
};

// Flat, Gouraud and Phong objects, a world-fixed spot and a directional light, two-sided and
// local-viewer lighting, sRGB output and back-face culling: the lighting paths a page can take.
const WebCase kCases[] = {
    {"spot_srgb", R"({"image": {"width": 160, "height": 120, "encoding": "srgb", "background": [0.1, 0.1, 0.15]},
      "render": {"cull": "back"},
      "camera": {"eye": [0, 1.5, 5], "center": [0, 0, 0], "fovy": 40},
      "lights": [{"position": [2, 3, 2, 1], "frame": "world", "spot_direction": [-0.5, -1, -0.5], "spot_cutoff": 45,
                  "spot_exponent": 8, "attenuation": [1, 0.05, 0.01]},
                 {"position": [-1, 0.5, 1, 0], "diffuse": [0.3, 0.3, 0.4]}],
      "light_model": {"local_viewer": true, "two_side": true},
      "objects": [{"shape": {"type": "sphere", "subdivisions": 3}, "shading": "phong", "transform": [{"translate": [-1.1, 0, 0]}],
                   "material": {"diffuse": [0.8, 0.3, 0.2], "specular": [1, 1, 1], "shininess": 40}},
                  {"shape": {"type": "torus"}, "shading": "gouraud", "transform": [{"translate": [1.1, 0, 0]}, {"rotate": [60, 1, 0, 0]}],
                   "material": {"diffuse": [0.2, 0.6, 0.9], "specular": [0.5, 0.5, 0.5], "shininess": 20}},
                  {"shape": {"type": "cube"}, "shading": "flat", "transform": [{"translate": [0, -1.2, -1]}, {"scale": [3, 0.2, 2]}],
                   "material": {"diffuse": [0.7, 0.7, 0.6]}}]})"},
    // OBJ materials chosen per vertex (the materialIndex attribute), Phong and Gouraud.
    {"obj_materials", "scenes/obj_materials.json"},
    // Emission textures (unit 1, emissionFactor per run) on GGX and Blinn-Phong materials.
    {"emission_texture", "scenes/emission_texture.json"},
    // GGX material maps (the mapped program: tangents, units 2-4, mapFlags and mapScales per run),
    // tangents generated for a plane, a cube and a sphere.
    {"material_maps", "scenes/material_maps.json"},
    // Alpha: blend spheres sorted back to front (their triangles too) over an opaque floor and
    // sphere, an untextured mask sphere at alpha 0.6 (drawn) and one at 0.4 (discarded).
    {"alpha", R"({"image": {"width": 160, "height": 120, "background": [0.1, 0.1, 0.15]},
      "render": {"sort_transparent": true},
      "camera": {"eye": [0, 1.5, 5], "center": [0, 0, 0], "fovy": 40},
      "lights": [{"position": [2, 3, 2, 1], "frame": "world"}],
      "objects": [{"shape": {"type": "sphere", "subdivisions": 3}, "shading": "phong", "transform": [{"translate": [0.5, 0, 0.8]}],
                   "material": {"diffuse": [0.2, 0.4, 0.9, 0.4], "specular": [1, 1, 1], "shininess": 40, "alpha_mode": "blend"}},
                  {"shape": {"type": "sphere", "subdivisions": 3}, "transform": [{"translate": [-0.5, 0, -0.3]}],
                   "material": {"diffuse": [0.9, 0.2, 0.1, 0.5], "alpha_mode": "blend"}},
                  {"shape": {"type": "sphere", "subdivisions": 3}, "transform": [{"translate": [0.3, 0.2, -1.5]}],
                   "material": {"diffuse": [0.9, 0.8, 0.2]}},
                  {"shape": {"type": "sphere", "subdivisions": 2}, "transform": [{"translate": [-1.6, 0.4, 0]}, {"scale": [0.4, 0.4, 0.4]}],
                   "material": {"diffuse": [0.3, 0.9, 0.3, 0.6], "alpha_mode": "mask"}},
                  {"shape": {"type": "sphere", "subdivisions": 2}, "transform": [{"translate": [1.6, 0.4, 0]}, {"scale": [0.4, 0.4, 0.4]}],
                   "material": {"diffuse": [0.3, 0.9, 0.3, 0.4], "alpha_mode": "mask"}},
                  {"shape": {"type": "cube"}, "shading": "flat", "transform": [{"translate": [0, -1.2, -1]}, {"scale": [3, 0.2, 2]}],
                   "material": {"diffuse": [0.7, 0.7, 0.6]}}]})"},
    // GGX beside Blinn-Phong in one program (the model picked per material), separate specular.
    {"ggx_mixed", R"({"image": {"width": 160, "height": 120, "background": [0.1, 0.1, 0.15]},
      "camera": {"eye": [0, 1.5, 5], "center": [0, 0, 0], "fovy": 40},
      "lights": [{"position": [2, 3, 2, 1], "frame": "world", "intensity": 12},
                 {"position": [-1, 0.5, 1, 0], "diffuse": [0.3, 0.3, 0.4], "intensity": 2}],
      "light_model": {"color_control": "separate_specular", "ambient": [0.05, 0.05, 0.05]},
      "render": {"shading": "phong"},
      "objects": [{"shape": {"type": "sphere", "subdivisions": 3}, "transform": [{"translate": [-1.1, 0, 0]}],
                   "material": {"reflection": "ggx", "base_color": [1, 0.78, 0.34], "metallic": 1, "roughness": 0.3}},
                  {"shape": {"type": "sphere", "subdivisions": 3}, "transform": [{"translate": [1.1, 0, 0]}],
                   "material": {"diffuse": [0.2, 0.6, 0.9], "specular": [0.5, 0.5, 0.5], "shininess": 20}},
                  {"shape": {"type": "cube"}, "transform": [{"translate": [0, -1.2, -1]}, {"scale": [3, 0.2, 2]}],
                   "material": {"reflection": "ggx", "base_color": [0.7, 0.7, 0.6], "roughness": 0.8}}]})"},
};

TEST(WebExport, FirstFrameInChromiumMatchesTheGlBackend) {
  const std::string browser = chromium();
  if (browser.empty()) GTEST_SKIP() << "chromium is not installed (apt-get install chromium)";
  for (const WebCase& c : kCases) {
    SCOPED_TRACE(c.name);
    const fs::path work = ::glint::testing::freshDir();
    std::string scene = "scene.json";
    if (std::string(c.scene).rfind("scenes/", 0) == 0) scene = shellQuote((fs::path(GLINT_SOURCE_DIR) / c.scene).string());
    else ::glint::testing::writeFile(work / "scene.json", c.scene);
    auto r = run(work, shellQuote(GLINT_BINARY) + " export-web " + scene + " -o web");
    ASSERT_EQ(r.code, 0) << r.err;
    r = run(work, shellQuote(GLINT_BINARY) + " render " + scene + " --backend gl -q -o gl.png");
    ASSERT_EQ(r.code, 0) << r.err;
    // The page is opaque (a canvas without alpha, composited): the gl image's alpha (the
    // material's diffuse alpha, below 1 for OBJ "d") has no counterpart, so only RGB is compared.
    Image expected = readPng(work / "gl.png");
    for (std::size_t i = 3; i < expected.rgba.size(); i += 4) expected.rgba[i] = 255;
    // A window the canvas's size showed only its top rows in headless Chromium 156 (the rest
    // black); a window larger by a margin shows it whole, at the top left, and is cropped.
    constexpr int kMargin = 64;
    r = run(work, screenshotCommand(browser, work / "profile", fs::absolute(work / "web" / "index.html"), work / "web.png",
                                    expected.width + kMargin, expected.height + kMargin));
    ASSERT_EQ(r.code, 0) << r.err;
    const Image shot = readPng(work / "web.png");
    ASSERT_EQ(shot.width, expected.width + kMargin);
    ASSERT_EQ(shot.height, expected.height + kMargin);
    const Image page = crop(shot, expected.width, expected.height);
    // The Mesa suite's tolerance (tests/mesa/README.md): at most 1% of pixels with a channel off
    // by more than 3/255, mean absolute difference at most 0.5/255.
    const ImageDiff d = compareImages(page, expected, 3);
    std::printf("[web %s] mean_abs=%.4f max_abs=%d fraction_over_3=%.5f\n", c.name, d.meanAbs, d.maxAbs, d.fractionOver);
    EXPECT_LE(d.fractionOver, 0.01);
    EXPECT_LE(d.meanAbs, 0.5);
    if (::testing::Test::HasFailure()) std::printf("[web %s] kept in %s\n", c.name, work.string().c_str());
    else fs::remove_all(work);
  }
}

// Textures travel in the page (every level) and are drawn as the gl backend draws them: a
// magnified checker (nearest, mirrored repeat, replace) and a trilinear floor receding in
// perspective (modulate, separate specular), an untextured material run beside a textured one.
Scene texturedScene() {
  auto checker = [](int size, int cell, std::array<std::uint8_t, 4> a, std::array<std::uint8_t, 4> b) {
    auto image = std::make_shared<TextureImage>();
    image->name = "checker";
    TextureLevel l;
    l.width = l.height = size;
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        const auto& c = ((x / cell + y / cell) % 2) ? b : a;
        l.rgba.insert(l.rgba.end(), c.begin(), c.end());
      }
    image->levels.push_back(std::move(l));
    buildMipmaps(*image);
    return std::shared_ptr<const TextureImage>(image);
  };
  auto quad = [](glm::vec2 p0, glm::vec2 p1, glm::vec2 st0, glm::vec2 st1) {
    auto m = std::make_shared<Mesh>();
    m->positions = {{p0.x, p0.y, 0}, {p1.x, p0.y, 0}, {p1.x, p1.y, 0}, {p0.x, p1.y, 0}};
    m->normals.assign(4, glm::vec3(0, 0, 1));
    m->texcoords = {{st0.x, st0.y}, {st1.x, st0.y}, {st1.x, st1.y}, {st0.x, st1.y}};
    m->indices = {0, 1, 2, 0, 2, 3};
    return m;
  };
  Scene s;
  s.image.width = 160;
  s.image.height = 120;
  s.camera.eye = {0, 1, 3};
  s.camera.center = {0, 0, -4};
  s.lightModel.colorControl = ColorControl::SeparateSpecular;
  Light l;
  l.position = {0.2f, 1.0f, 0.6f, 0.0f};
  s.lights.push_back(l);
  Object floor;
  floor.name = "floor";
  floor.mesh = quad({-4, -30}, {4, 2}, {0, 0}, {8, 32});
  floor.worldFromObject = glm::mat4(glm::vec4(1, 0, 0, 0), glm::vec4(0, 0, -1, 0), glm::vec4(0, 1, 0, 0), glm::vec4(0, -0.5f, 0, 1));
  Texture t;
  t.image = checker(64, 8, {220, 40, 30, 255}, {240, 230, 200, 255});
  t.matrix = glm::mat4(glm::vec4(0.5f, 0, 0, 0), glm::vec4(0, 1.5f, 0, 0), glm::vec4(0, 0, 1, 0), glm::vec4(0.1f, 0, 0, 1));
  floor.material.texture = t;
  floor.material.specular = {0.5f, 0.5f, 0.5f, 1};
  floor.material.shininess = 10;
  // Colour material composes with the texture (a _color_material_textured program).
  auto floorMesh = std::make_shared<Mesh>(*floor.mesh);
  floorMesh->colors = {{1, 0.5f, 0.5f, 1}, {0.5f, 1, 0.5f, 1}, {0.5f, 0.5f, 1, 1}, {1, 1, 1, 1}};
  floor.mesh = floorMesh;
  floor.colorMaterial = ColorMaterial{ColorMaterialMode::AmbientAndDiffuse, Face::FrontAndBack};
  s.objects.push_back(floor);
  // Two triangles, two materials: the first textured (replace, nearest, mirrored), the second not.
  auto m = std::make_shared<Mesh>();
  const auto q = quad({-0.6f, 0.0f}, {0.6f, 1.0f}, {-1, -1}, {2, 2});
  for (std::uint32_t i : q->indices) {
    m->positions.push_back(q->positions[i]);
    m->normals.push_back(q->normals[i]);
    m->texcoords.push_back(q->texcoords[i]);
    m->indices.push_back(std::uint32_t(m->indices.size()));
  }
  Material a, b;
  Texture tq;
  tq.image = checker(4, 1, {20, 60, 200, 255}, {250, 250, 250, 255});
  tq.env = TextureEnv::Replace;
  tq.minFilter = tq.magFilter = TextureFilter::Nearest;
  tq.wrapS = tq.wrapT = TextureWrap::MirroredRepeat;
  a.texture = tq;
  b.diffuse = {0.2f, 0.8f, 0.3f, 1};
  m->materials = {a, b};
  m->vertexMaterial = {0, 0, 0, 1, 1, 1};
  Object sign;
  sign.name = "sign";
  sign.mesh = m;
  sign.useMeshMaterials = true;
  sign.shading = Shading::Phong;
  s.objects.push_back(sign);
  return s;
}

TEST(WebExport, TexturedSceneInChromiumMatchesTheGlBackend) {
  const std::string browser = chromium();
  if (browser.empty()) GTEST_SKIP() << "chromium is not installed (apt-get install chromium)";
  const Scene scene = texturedScene();
  const fs::path work = ::glint::testing::freshDir();
  const fs::path page = writeWebPage(scene, work / "web");
  Image expected = renderGl(scene);
  for (std::size_t i = 3; i < expected.rgba.size(); i += 4) expected.rgba[i] = 255;
  constexpr int kMargin = 64;
  auto r = run(work, screenshotCommand(browser, work / "profile", fs::absolute(page), work / "web.png", expected.width + kMargin,
                                       expected.height + kMargin));
  ASSERT_EQ(r.code, 0) << r.err;
  const Image shot = readPng(work / "web.png");
  ASSERT_EQ(shot.width, expected.width + kMargin);
  const Image got = crop(shot, expected.width, expected.height);
  const ImageDiff d = compareImages(got, expected, 3);
  std::printf("[web textured] mean_abs=%.4f max_abs=%d fraction_over_3=%.5f\n", d.meanAbs, d.maxAbs, d.fractionOver);
  EXPECT_LE(d.fractionOver, 0.01);
  EXPECT_LE(d.meanAbs, 0.5);
  // The textures show: without them the gl backend's image is another.
  Scene plain = scene;
  for (Object& o : plain.objects) {
    o.material.texture.reset();
    if (o.mesh) {
      auto m = std::make_shared<Mesh>(*o.mesh);
      for (Material& mm : m->materials) mm.texture.reset();
      o.mesh = m;
    }
  }
  Image untextured = renderGl(plain);
  for (std::size_t i = 3; i < untextured.rgba.size(); i += 4) untextured.rgba[i] = 255;
  EXPECT_GT(compareImages(untextured, expected, 3).fractionOver, 0.2);
  // The page carries the textured programs and the texels.
  const std::string html = readFile(page);
  EXPECT_NE(html.find("phong_textured"), std::string::npos);
  EXPECT_NE(html.find("gouraud_color_material_textured"), std::string::npos);
  EXPECT_NE(html.find("\"textures\""), std::string::npos);
  if (::testing::Test::HasFailure()) {
    writePng(work / "gl.png", expected);
    std::printf("[web textured] kept in %s\n", work.string().c_str());
  } else {
    fs::remove_all(work);
  }
}

TEST(WebExport, ErrorsAreOneLine) {
  const fs::path work = ::glint::testing::freshDir();
  auto r = run(work, shellQuote(GLINT_BINARY) + " export-web missing.json -o web");
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(r.err.rfind("glint: error: ", 0), 0u) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  ::glint::testing::writeFile(work / "scene.json", kCases[0].scene);
  ::glint::testing::writeFile(work / "file", "not a directory");
  r = run(work, shellQuote(GLINT_BINARY) + " export-web scene.json -o file/web");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err.rfind("glint: error: ", 0), 0u) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  EXPECT_FALSE(fs::exists(work / "file" / "web"));
}

TEST(WebExport, PageHoldsTheEs300ProgramsAndUniformsJson) {
  const fs::path work = ::glint::testing::freshDir();
  ::glint::testing::writeFile(work / "scene.json", kCases[0].scene);
  ASSERT_EQ(run(work, shellQuote(GLINT_BINARY) + " export-web scene.json -o web").code, 0);
  ASSERT_EQ(run(work, shellQuote(GLINT_BINARY) + " shaders scene.json --glsl 300es -o glsl").code, 0);
  const std::string html = readFile(work / "web" / "index.html");
  EXPECT_NE(html.find("\"glsl\": \"300es\""), std::string::npos);
  EXPECT_NE(html.find("#version 300 es"), std::string::npos);
  // uniforms.json verbatim (with '<' escaped, which it has none of).
  const std::string uniforms = readFile(work / "glsl" / "uniforms.json");
  EXPECT_NE(html.find(uniforms.substr(0, uniforms.size() - 1)), std::string::npos);
  fs::remove_all(work);
}

}  // namespace
}  // namespace glint
