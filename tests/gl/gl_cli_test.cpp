// The glint command's gl parts as a user runs them: `render --backend gl`, `bench --backend gl`,
// `shaders`, and the one-line errors (exit 1 when no EGL display can be opened, 2 for usage).
#include "gl_test_util.h"

#include "../exr_read.h"
#include "../test_util.h"

#include <glint/io.h>

#include <gtest/gtest.h>

#include <fstream>
#include <regex>

namespace glint::gltest {
namespace {

namespace fs = std::filesystem;

using Result = ::glint::testing::CommandResult;
using ::glint::testing::readFile;

class GlCli : public ::testing::Test {
protected:
  void SetUp() override { work_ = ::glint::testing::freshDir(); }
  // Runs glint with `args` in the work directory; `env` is prepended (VAR=value ...).
  Result glint(const std::string& args, const std::string& env = "") {
    const std::string cmd = "cd '" + work_.string() + "' && " + env + " '" + GLINT_BINARY + "' " + args;
    const Result r = ::glint::testing::runShell(cmd, work_ / "out.txt", work_ / "err.txt");
    fs::remove(work_ / "out.txt");
    fs::remove(work_ / "err.txt");
    return r;
  }
  static std::string source(const std::string& rel) { return "'" + (fs::path(GLINT_SOURCE_DIR) / rel).string() + "'"; }
  static bool oneErrorLine(const Result& r) {
    return r.err.rfind("glint: error: ", 0) == 0 && r.err.find('\n') == r.err.size() - 1;
  }
  fs::path work_;
};

TEST_F(GlCli, RenderBackendGlMatchesTheRasterizer) {
  const std::string scene = source("scenes/two_sided.json");
  ASSERT_EQ(glint("render " + scene + " --backend gl -o gl.png").code, 0);
  ASSERT_EQ(glint("render " + scene + " --backend raster -o raster.png").code, 0);
  expectAgree(readPng(work_ / "gl.png"), readPng(work_ / "raster.png"), "cli_two_sided", "gl", "raster");
  Result r = glint("render --backend gl --width 64 --height 48 --shading phong --threads 2 -o default.png");
  ASSERT_EQ(r.code, 0) << r.err;
  const Image img = readPng(work_ / "default.png");
  EXPECT_EQ(img.width, 64);
  EXPECT_EQ(img.height, 48);
}

// render.backend in the scene chooses the backend; --backend overrides it; render.gl.display
// "mesa" renders on Mesa's surfaceless platform (llvmpipe here) like the default choice.
TEST_F(GlCli, SceneChoosesTheBackendAndTheFlagOverridesIt) {
  const std::string body = R"("image": {"width": 40, "height": 30}, "lights": [{"position": [1, 1, 1, 0]}],
      "objects": [{"shape": {"type": "torus"}, "shading": "phong", "material": {"specular": [1, 1, 1], "shininess": 30}}])";
  std::ofstream(work_ / "gl.json") << "{\"render\": {\"backend\": \"gl\", \"gl\": {\"display\": \"mesa\"}}, " << body << "}";
  std::ofstream(work_ / "plain.json") << "{" << body << "}";
  for (const std::string& args : {std::string("render gl.json -o scene_gl.png"), std::string("render plain.json --backend gl -o flag_gl.png"),
                                  std::string("render gl.json --backend raster -o flag_raster.png"),
                                  std::string("render plain.json -o raster.png")}) {
    Result r = glint(args);
    ASSERT_EQ(r.code, 0) << args << ": " << r.err;
  }
  EXPECT_EQ(readFile(work_ / "scene_gl.png"), readFile(work_ / "flag_gl.png"));
  EXPECT_EQ(readFile(work_ / "flag_raster.png"), readFile(work_ / "raster.png"));
  // The two backends agree within the differential suite's tolerance; bench names the backend used.
  expectAgree(readPng(work_ / "scene_gl.png"), readPng(work_ / "raster.png"), "cli_scene_backend", "gl", "raster");
  Result bench = glint("bench gl.json --frames 1");
  ASSERT_EQ(bench.code, 0) << bench.err;
  EXPECT_NE(bench.out.find("backend=gl renderer=\""), std::string::npos) << bench.out;
  bench = glint("bench plain.json --frames 1 --threads 2");
  EXPECT_NE(bench.out.find("backend=raster threads=2"), std::string::npos) << bench.out;
}

// A GGX sphere lit from the eye (reflection "ggx" in the scene file): at the centre pixel
// n = v = l, so the value is the hand-computed head-on one, (0.2953903, 0.1426016, 0.1120438)
// (tests/shading/lighting_ggx_test.cpp) -> bytes 75, 36, 29 in linear 8-bit; both backends, every
// shading. A path render warns that it lights the GL terms instead.
TEST_F(GlCli, GgxSphereCentreIsTheHandValueInBothBackends) {
  std::ofstream(work_ / "ggx.json") << R"({
    "image": {"width": 33, "height": 33, "encoding": "linear", "background": [0, 0, 0, 1]},
    "camera": {"projection": "orthographic", "left": -1.2, "right": 1.2, "bottom": -1.2, "top": 1.2, "eye": [0, 0, 3]},
    "light_model": {"ambient": [0, 0, 0]},
    "lights": [{"position": [0, 0, 1, 0]}],
    "objects": [{"shape": {"type": "sphere", "subdivisions": 5},
                 "material": {"reflection": "ggx", "base_color": [0.8, 0.3, 0.2], "roughness": 0.5}}]})";
  for (const char* backend : {"raster", "gl"})
    for (const char* shading : {"phong", "gouraud"}) {
      const std::string out = std::string(backend) + "_" + shading + ".png";
      Result r = glint(std::string("render ggx.json --backend ") + backend + " --shading " + shading + " -o " + out);
      ASSERT_EQ(r.code, 0) << r.err;
      EXPECT_EQ(r.err, "");
      const Image img = readPng(work_ / out);
      const std::uint8_t* px = img.pixel(16, 16);
      EXPECT_NEAR(int(px[0]), 75, 1) << out;
      EXPECT_NEAR(int(px[1]), 36, 1) << out;
      EXPECT_NEAR(int(px[2]), 29, 1) << out;
    }
  expectAgree(readPng(work_ / "gl_phong.png"), readPng(work_ / "raster_phong.png"), "cli_ggx_sphere", "gl", "raster");
  Result path = glint("render ggx.json --backend path -o path.png");
  ASSERT_EQ(path.code, 0) << path.err;
  EXPECT_NE(path.err.find("the path backend ignores reflection \"ggx\""), std::string::npos) << path.err;
}

// glTF materials are GGX by default; --legacy-materials keeps the Blinn-Phong mapping (and the
// linear encoding that goes with it), for render, bench and shaders alike.
TEST_F(GlCli, LegacyMaterialsFlag) {
  std::ofstream(work_ / "box.json") << R"({"image": {"width": 48, "height": 48},
    "objects": [{"shape": {"type": "mesh", "path": ")" << (fs::path(GLINT_SOURCE_DIR) / "scenes/models/textured_box.glb").string()
                                     << R"("}}]})";
  for (const char* backend : {"raster", "gl"}) {
    const std::string b = backend;
    ASSERT_EQ(glint("render box.json --backend " + b + " -o " + b + "_ggx.png").code, 0);
    Result r = glint("render box.json --legacy-materials --backend " + b + " -o " + b + "_legacy.png");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(readFile(work_ / (b + "_ggx.png")), readFile(work_ / (b + "_legacy.png"))) << b;
  }
  expectAgree(readPng(work_ / "gl_ggx.png"), readPng(work_ / "raster_ggx.png"), "cli_ggx_box", "gl", "raster");
  expectAgree(readPng(work_ / "gl_legacy.png"), readPng(work_ / "raster_legacy.png"), "cli_legacy_box", "gl", "raster");
  Result sh = glint("shaders box.json --shading phong -o ggx");
  ASSERT_EQ(sh.code, 0) << sh.err;
  // GGX under Phong: the base colour texture is a material map (the mapped program).
  EXPECT_NE(readFile(work_ / "ggx" / "phong_textured_mapped.frag").find("GGX (Cook-Torrance"), std::string::npos);
  sh = glint("shaders box.json --shading phong --legacy-materials -o legacy");
  ASSERT_EQ(sh.code, 0) << sh.err;
  EXPECT_EQ(readFile(work_ / "legacy" / "phong_textured.frag").find("GGX"), std::string::npos);
  EXPECT_EQ(glint("bench box.json --legacy-materials --frames 1").code, 0);
  // glint info names each object's reflection model.
  std::ofstream(work_ / "mixed.json") << R"({"objects": [{"name": "gold", "shape": {"type": "sphere"}, "material": {"reflection": "ggx"}},
      {"name": "plain", "shape": {"type": "cube"}}]})";
  const Result info = glint("info mixed.json");
  ASSERT_EQ(info.code, 0) << info.err;
  EXPECT_NE(info.out.find("gouraud shading, ggx reflection\n"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("gouraud shading, blinn-phong reflection\n"), std::string::npos) << info.out;
}

TEST_F(GlCli, BenchBackendGlReportsTheRendererAndEndsWithMsPerFrame) {
  Result r = glint("bench " + source("bench/scenes/torus.json") + " --backend gl --frames 3 --width 128 --height 128 --threads 2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("backend=gl renderer=\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("frame=draw+glFinish+glReadPixels"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("frames=3"), std::string::npos) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(\nms_per_frame=[0-9]+(\.[0-9]+)? fps=[0-9]+(\.[0-9]+)?\n$)"))) << r.out;
}

TEST_F(GlCli, NoEglDisplayIsAOneLineIoError) {
  // GLVND with no vendor library finds no EGL implementation at all.
  Result r = glint("render --backend gl -o x.png", "__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json");
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_TRUE(oneErrorLine(r)) << r.err;
  EXPECT_NE(r.err.find("no EGL display could be opened"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(work_ / "x.png"));
}

TEST_F(GlCli, ShadersWritesProgramsAndUniforms) {
  Result r = glint("shaders " + source("scenes/default.json") + " -o out");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"flat.vert", "flat.frag", "gouraud.vert", "gouraud.frag", "phong.vert", "phong.frag", "uniforms.json"}) {
    EXPECT_TRUE(fs::exists(work_ / "out" / f)) << f;
    EXPECT_NE(r.out.find(f), std::string::npos) << r.out;
  }
  r = glint("shaders " + source("scenes/default.json") + " --shading phong --glsl 300es -o es3");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(work_ / "es3" / "phong.frag"));
  EXPECT_FALSE(fs::exists(work_ / "es3" / "flat.vert"));
  EXPECT_EQ(readFile(work_ / "es3" / "phong.frag").rfind("#version 300 es\n", 0), 0u);
  r = glint("shaders " + source("scenes/default.json") + " --shading gouraud --glsl 100 -o es2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(readFile(work_ / "es2" / "gouraud.vert").rfind("#version 100\n", 0), 0u);
  // The default output directory is the current one.
  r = glint("shaders " + source("scenes/materials.json") + " --shading gouraud");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(work_ / "gouraud.vert"));
  EXPECT_TRUE(fs::exists(work_ / "uniforms.json"));
}

// Like render, bench and view, shaders without SCENE takes the embedded default scene
// (scenes/default.json): the same files as naming that file.
TEST_F(GlCli, ShadersWithoutSceneExportsTheDefaultScene) {
  Result r = glint("shaders -o def");
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(glint("shaders " + source("scenes/default.json") + " -o ref").code, 0);
  for (const char* f : {"flat.vert", "flat.frag", "gouraud.vert", "gouraud.frag", "phong.vert", "phong.frag", "uniforms.json"}) {
    ASSERT_TRUE(fs::exists(work_ / "def" / f)) << f;
    EXPECT_EQ(readFile(work_ / "def" / f), readFile(work_ / "ref" / f)) << f;
  }
}

TEST_F(GlCli, ShadersUsageAndSceneErrorsExit2) {
  Result r = glint("shaders " + source("scenes/default.json") + " --glsl 100 -o x");  // has a flat object
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(oneErrorLine(r)) << r.err;
  EXPECT_NE(r.err.find("flat"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(work_ / "x"));
  for (const char* args : {"shaders s.json --glsl 450", "shaders s.json --shading toon", "render --backend vulkan",
                           "bench --backend"}) {
    r = glint(args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_TRUE(oneErrorLine(r)) << args << ": " << r.err;
  }
  r = glint("shaders missing.json");
  EXPECT_EQ(r.code, 2) << r.err;  // as `glint render missing.json`
  EXPECT_TRUE(oneErrorLine(r)) << r.err;
}

TEST_F(GlCli, HelpMentionsTheGlOptions) {
  EXPECT_NE(glint("--help").out.find("shaders"), std::string::npos);
  EXPECT_NE(glint("render --help").out.find("--backend"), std::string::npos);
  EXPECT_NE(glint("bench --help").out.find("--backend"), std::string::npos);
  const std::string h = glint("shaders --help").out;
  for (const char* m : {"--shading", "--glsl", "--output", "SCENE"}) EXPECT_NE(h.find(m), std::string::npos) << m;
}

}  // namespace
}  // namespace glint::gltest

namespace glint::gltest {
namespace {

// Hardening class 2: lights with nothing to draw (or a glTF with no drawable node) draw the
// background; class 8: more lights than the gl backend's specialised shaders take is a one-line
// error naming the limit, at once, not a compile that runs for minutes.
TEST_F(GlCli, LightsWithoutObjectsAndTooManyLights) {
  std::ofstream(work_ / "empty.json") << R"({"image": {"width": 8, "height": 8, "background": [0.2, 0.4, 0.6, 1]},
                                            "lights": [{"position": [0, 0, 1, 0]}]})";
  Result r = glint("render empty.json --backend gl -o e.png");
  ASSERT_EQ(r.code, 0) << r.err;
  const Image img = readPng(work_ / "e.png");
  EXPECT_EQ(int(img.pixel(3, 3)[0]), 51);  // 0.2 * 255
  EXPECT_EQ(int(img.pixel(3, 3)[2]), 153);
  std::string lights;
  for (int i = 0; i < 1000; ++i) lights += std::string(i ? "," : "") + R"({"position": [0, 0, 1, 0], "diffuse": [0.001, 0.001, 0.001]})";
  std::ofstream(work_ / "many.json") << R"({"image": {"width": 8, "height": 8}, "lights": [)" << lights
                                     << R"(], "objects": [{"shape": {"type": "cube"}}]})";
  r = glint("render many.json --backend gl -o m.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "glint: error: gl: render.gl.lighting \"forward\" draws at most 64 enabled lights (its shaders are specialised "
                   "per light); this scene has 1000: set render.gl.lighting \"clustered\" (or \"deferred\"), or use --backend raster\n");
  EXPECT_FALSE(fs::exists(work_ / "m.png"));
  EXPECT_EQ(glint("render many.json -o m.png").code, 0);  // the rasterizer takes any number
}

}  // namespace
}  // namespace glint::gltest

namespace glint::gltest {
namespace {

// The gl backend's film is its 8-bit framebuffer decoded exactly: the .exr it writes (read back by
// OpenEXR) encodes to the bytes of its PNG, in both encodings.
TEST_F(GlCli, ExrOfTheGlBackendEncodesToItsPng) {
  for (const char* encoding : {"linear", "srgb"}) {
    SCOPED_TRACE(encoding);
    std::ofstream(work_ / "s.json") << R"({"image": {"width": 20, "height": 14, "exr": "float", "encoding": ")" << encoding
                                    << R"("}, "lights": [{"position": [1, 1, 1, 0]}], "objects": [{"shape": {"type": "sphere"},
                                          "shading": "phong", "material": {"specular": [1, 1, 1], "shininess": 20}}]})";
    ASSERT_EQ(glint("render s.json --backend gl -o g.png").code, 0);
    Result r = glint("render s.json --backend gl -o g.exr");
    ASSERT_EQ(r.code, 0) << r.err;
    const Image png = readPng(work_ / "g.png");
    const ::glint::testing::ExrRgba exr = ::glint::testing::readExrRgba(work_ / "g.exr");
    ASSERT_EQ(exr.width, 20);
    ASSERT_EQ(exr.height, 14);
    Film film(20, 14);
    film.rgba = exr.rgba;
    ImageSettings settings;
    settings.encoding = std::string(encoding) == "srgb" ? Encoding::Srgb : Encoding::Linear;
    EXPECT_TRUE(encode(film, encoderFor(settings)).rgba == png.rgba);
  }
}

}  // namespace
}  // namespace glint::gltest

namespace glint::gltest {
namespace {

// image.exposure applies to the gl backend's PNG too: its framebuffer decoded, scaled, encoded.
TEST_F(GlCli, ExposureAppliesToTheGlBackendsPng) {
  const std::string body = R"("lights": [{"position": [1, 1, 1, 0]}], "objects": [{"shape": {"type": "sphere"}}])";
  std::ofstream(work_ / "one.json") << R"({"image": {"width": 16, "height": 12}, )" << body << "}";
  std::ofstream(work_ / "two.json") << R"({"image": {"width": 16, "height": 12, "exposure": 2}, )" << body << "}";
  ASSERT_EQ(glint("render one.json --backend gl -o one.png").code, 0);
  ASSERT_EQ(glint("render two.json --backend gl -o two.png").code, 0);
  const Image one = readPng(work_ / "one.png"), two = readPng(work_ / "two.png");
  ImageSettings settings;
  settings.exposure = 2.0f;
  EXPECT_TRUE(encode(decode(one, Encoding::Linear), encoderFor(settings)).rgba == two.rgba);
  EXPECT_FALSE(one.rgba == two.rgba);
}

}  // namespace
}  // namespace glint::gltest
