// The gl backend against the software rasterizer (flat, Gouraud, Phong and each scene as written,
// on every tests/mesa/scenes/*.json and scenes/*.json) and against Mesa's legacy fixed-function
// pipeline (Gouraud and flat), with the Mesa suite's tolerance.
#include "gl_test_util.h"

#include "../mesa/mesa_gl.h"
#include "gl/egl_context.h"
#include "gl/gl_program.h"

#include <glint/error.h>
#include <glint/gl.h>
#include <glint/io.h>
#include <glint/raster.h>

#include <gtest/gtest.h>

#include <algorithm>

#include <glm/gtc/matrix_transform.hpp>

#include <cstdio>

namespace glint::gltest {
namespace {

namespace fs = std::filesystem;

struct Case {
  fs::path file;
  std::optional<Shading> shading;
};

void PrintTo(const Case& c, std::ostream* os) { *os << sceneName(c.file) << " " << shadingName(c.shading); }

std::vector<Case> rasterCases() {
  std::vector<Case> cases;
  for (const fs::path& f : allSceneFiles())
    for (std::optional<Shading> s : {std::optional<Shading>(), std::optional<Shading>(Shading::Flat),
                                     std::optional<Shading>(Shading::Gouraud), std::optional<Shading>(Shading::Phong)})
      cases.push_back({f, s});
  return cases;
}

std::string caseName(const ::testing::TestParamInfo<Case>& info) {
  return sceneName(info.param.file) + "_" + shadingName(info.param.shading);
}

class GlVsRaster : public ::testing::TestWithParam<Case> {};

TEST_P(GlVsRaster, ImagesAgree) {
  const Scene scene = withShading(loadScene(GetParam().file), GetParam().shading);
  if (scene.render.gl.lighting == GlLighting::Forward &&
      std::count_if(scene.lights.begin(), scene.lights.end(), [](const Light& l) { return l.enabled; }) > 64) {
    EXPECT_THROW(renderGl(scene), Error);  // forward programs hold at most 64 lights
    return;
  }
  const Image gl = renderGl(scene);
  const Image raster = rasterize(scene);
  expectAgree(gl, raster, sceneName(GetParam().file) + "_" + shadingName(GetParam().shading), "gl", "raster");
}

INSTANTIATE_TEST_SUITE_P(Scenes, GlVsRaster, ::testing::ValuesIn(rasterCases()), caseName);

std::vector<Case> mesaCases() {
  std::vector<Case> cases;
  for (const fs::path& f : allSceneFiles())
    for (Shading s : {Shading::Gouraud, Shading::Flat}) cases.push_back({f, s});
  return cases;
}

class GlVsMesaFixedFunction : public ::testing::TestWithParam<Case> {};

TEST_P(GlVsMesaFixedFunction, ImagesAgree) {
  const Scene scene = withShading(loadScene(GetParam().file), GetParam().shading);
  try {
    mesa::checkRepresentable(scene, mesa::MesaContext::instance().maxLights());
  } catch (const std::runtime_error& e) {
    GTEST_SKIP() << "not expressible in fixed-function GL: " << e.what();
  }
  const Image mesa = mesa::renderWithMesa(scene);
  const Image gl = renderGl(scene);
  expectAgree(gl, mesa, sceneName(GetParam().file) + "_" + shadingName(GetParam().shading), "gl", "mesa_ff");
}

INSTANTIATE_TEST_SUITE_P(Scenes, GlVsMesaFixedFunction, ::testing::ValuesIn(mesaCases()), caseName);

// Every test/mesa scene must be comparable with the fixed-function pipeline under Gouraud, so the
// suite above cannot silently skip its way to green.
TEST(GlVsMesaFixedFunctionCoverage, MesaScenesAreRepresentable) {
  const int maxLights = mesa::MesaContext::instance().maxLights();
  for (const fs::path& f : allSceneFiles()) {
    if (sceneName(f).rfind("mesa_", 0) != 0) continue;
    EXPECT_NO_THROW(mesa::checkRepresentable(withShading(loadScene(f), Shading::Gouraud), maxLights)) << f;
  }
}

// render.normalize in the generated GLSL: scenes 18 and 19 in each of the three modes (the files
// set one each), against the rasterizer in every shading and against Mesa's GL_NORMALIZE /
// GL_RESCALE_NORMAL in the fixed-function ones.
TEST(GlBackend, EveryNormalizeModeAgreesWithRasterAndMesa) {
  for (const char* file : {"18_normalize_off.json", "19_normalize_rescale.json"})
    for (NormalizeMode mode : {NormalizeMode::Always, NormalizeMode::Rescale, NormalizeMode::Off}) {
      Scene base = loadScene(fs::path(GLINT_SOURCE_DIR) / "tests" / "mesa" / "scenes" / file);
      base.render.normalize = mode;
      const std::string label = std::string(file).substr(0, 2) + "_" + nameOf(mode);
      for (Shading sh : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
        const Scene s = withShading(base, sh);
        const Image gl = renderGl(s);
        expectAgree(gl, rasterize(s), label + "_" + nameOf(sh), "gl", "raster");
        if (sh != Shading::Phong) expectAgree(gl, mesa::renderWithMesa(s), label + "_" + nameOf(sh), "gl", "mesa_ff");
      }
    }
}

TEST(GlBackend, ReportsRendererAndPlatform) {
  Scene scene = defaultScene();
  scene.image.width = scene.image.height = 8;
  GlRenderer r(scene);
  std::printf("[ renderer ] %s (EGL platform: %s)\n", r.renderer().c_str(), r.platform().c_str());
  EXPECT_FALSE(r.renderer().empty());
  EXPECT_TRUE(r.platform() == "surfaceless" || r.platform() == "device" || r.platform() == "default") << r.platform();
}

TEST(GlBackend, RendererReusesItsBuffersAndIsDeterministic) {
  const Scene scene = loadScene(fs::path(GLINT_SOURCE_DIR) / "scenes" / "spotlights.json");
  GlRenderer r(scene);
  Image a, b;
  r.render(a);
  r.render(b);
  EXPECT_EQ(a.rgba, b.rgba);
  EXPECT_EQ(renderGl(scene).rgba, a.rgba);
}

// A scene with no lights has no Lights block; one with many lights a large one; sRGB output and
// an empty object still render; Phong reflection with a local viewer, two-sided, separate specular.
TEST(GlBackend, NoLightsManyLightsSrgbPhongReflectionAndEmptyObjects) {
  Scene base = loadScene(fs::path(GLINT_SOURCE_DIR) / "tests" / "mesa" / "scenes" / "09_eight_lights.json");
  for (int variant = 0; variant < 4; ++variant) {
    Scene s = base;
    if (variant == 0) s.lights.clear();
    if (variant == 1) {
      for (int k = 0; k < 3; ++k) s.lights.insert(s.lights.end(), base.lights.begin(), base.lights.end());  // 32 lights
      for (Light& l : s.lights) l.diffuse *= 0.25f;
    }
    if (variant == 2) {
      s.image.encoding = Encoding::Srgb;
      Object empty;
      empty.name = "empty";
      empty.mesh = std::make_shared<const Mesh>();
      s.objects.push_back(empty);
    }
    if (variant == 3) {
      s.render.reflection = Reflection::Phong;
      s.lightModel.localViewer = true;
      s.lightModel.twoSide = true;
      s.lightModel.colorControl = ColorControl::SeparateSpecular;
      s.image.encoding = Encoding::Srgb;
    }
    for (Shading sh : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
      const Scene scene = withShading(s, sh);
      expectAgree(renderGl(scene), rasterize(scene),
                  std::string("variant") + std::to_string(variant) + "_" + shadingName(sh), "gl", "raster");
    }
  }
}

// Meshes with their own materials: a per-vertex material index selects the prepared material, as
// in the rasterizer (tests/raster: MeshMaterials).
TEST(GlBackend, MeshMaterialsPerVertex) {
  Scene s = meshMaterialScene();
  for (bool twoSide : {false, true}) {
    s.lightModel.twoSide = twoSide;
    for (Shading sh : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
      const Scene scene = withShading(s, sh);
      const Image gl = renderGl(scene);
      expectAgree(gl, rasterize(scene), std::string("mesh_materials_") + (twoSide ? "two_side_" : "") + shadingName(sh),
                  "gl", "raster");
      Scene single = scene;
      single.objects.at(0).useMeshMaterials = false;
      EXPECT_NE(renderGl(single).rgba, gl.rgba) << "the mesh materials made no difference";
    }
  }
}

TEST(GlBackend, ShaderCompileErrorsAreOneLineIoErrors) {
  gl::EglContext context;
  const std::string vs = "#version 330 core\nvoid main() { gl_Position = vec4(0.0); }\n";
  const std::string fs = "#version 330 core\nout vec4 c;\nvoid main() { c = vec4(undeclared); }\n";
  try {
    gl::linkProgram("test", vs, fs);
    FAIL() << "no error for a broken fragment shader";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Io);
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_NE(what.find("gl: the test fragment shader failed to compile: "), std::string::npos) << what;
    EXPECT_NE(what.find("undeclared"), std::string::npos) << what;  // the GL info log's first line
  }
}

TEST(GlBackend, ImageLargerThanTheGlAllowsIsAnIoError) {
  Scene s = defaultScene();
  s.image.width = 1 << 20;
  s.image.height = 1;
  try {
    renderGl(s);
    FAIL() << "no error for a 1048576-pixel-wide image";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Io);
    EXPECT_NE(std::string(e.what()).find("GL_MAX_RENDERBUFFER_SIZE"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace glint::gltest
