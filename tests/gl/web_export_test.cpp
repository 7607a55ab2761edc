// `glint export-web` in a real browser: the page headless Chromium draws (WebGL 2 on SwiftShader,
// no GPU needed) against `glint render --backend gl` of the same scene. Skipped without chromium
// (Debian: apt-get install chromium).
#include "../test_util.h"

#include <glint/compare.h>
#include <glint/io.h>

#include <gtest/gtest.h>

#include <cstdio>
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
