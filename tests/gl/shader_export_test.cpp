// Shader export round trip: `glint shaders` output compiled and fed from uniforms.json by a
// separate program (exported_program.cpp) must render the gl backend's image. GLSL 3.30 on an
// OpenGL 3.3 core context (the same program text and values: identical bytes), GLSL ES 3.00 on an
// OpenGL ES 3.0 context and GLSL ES 1.00 on an OpenGL ES 2.0 context (the Mesa suite's tolerance).
#include "exported_program.h"
#include "gl_test_util.h"

#include "../mesa/mesa_test_util.h"
#include "../test_util.h"

#include <glint/error.h>
#include <glint/gl.h>
#include <glint/io.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>

namespace glint::gltest {
namespace {

namespace fs = std::filesystem;

struct Case {
  fs::path file;
  GlslVersion version;
  std::optional<Shading> shading;
};

const char* versionName(GlslVersion v) { return v == GlslVersion::Glsl330 ? "glsl330" : v == GlslVersion::Essl300 ? "essl300" : "essl100"; }
gl::Api apiFor(GlslVersion v) {
  return v == GlslVersion::Glsl330 ? gl::Api::GlCore33 : v == GlslVersion::Essl300 ? gl::Api::Gles3 : gl::Api::Gles2;
}

void PrintTo(const Case& c, std::ostream* os) {
  *os << sceneName(c.file) << " " << versionName(c.version) << " " << shadingName(c.shading);
}

std::vector<Case> cases() {
  std::vector<Case> out;
  for (const fs::path& f : allSceneFiles()) {
    out.push_back({f, GlslVersion::Glsl330, std::nullopt});
    out.push_back({f, GlslVersion::Glsl330, Shading::Phong});
    out.push_back({f, GlslVersion::Essl300, std::nullopt});
    // GLSL ES 1.00 has no flat interpolation: Gouraud and Phong only.
    out.push_back({f, GlslVersion::Essl100, Shading::Gouraud});
    out.push_back({f, GlslVersion::Essl100, Shading::Phong});
  }
  return out;
}

std::string caseName(const ::testing::TestParamInfo<Case>& info) {
  return sceneName(info.param.file) + "_" + versionName(info.param.version) + "_" + shadingName(info.param.shading);
}

class ShaderExport : public ::testing::TestWithParam<Case> {};

TEST_P(ShaderExport, RoundTripRendersTheGlBackendsImage) {
  const Case& c = GetParam();
  const Scene scene = withShading(loadScene(c.file), c.shading);
  if (std::count_if(scene.lights.begin(), scene.lights.end(), [](const Light& l) { return l.enabled; }) > 64) {
    // glint shaders exports forward programs only: past 64 lights it refuses (tested below).
    EXPECT_THROW(exportShaders(scene, c.version), Error);
    return;
  }
  const fs::path dir = glint::testing::freshDir();
  writeShaderFiles(exportShaders(scene, c.version), dir);
  // OpenGL ES has no glPolygonMode: its programs are held against the gl backend drawing filled.
  Scene drawn = scene;
  if (c.version != GlslVersion::Glsl330) drawn.render.polygonMode = {};
  // Outlines are the backends' post pass over the finished frame, not part of the exported programs.
  drawn.render.outline.reset();
  drawn.render.shadows = Shadows::None;  // nor are the shadow maps (the backend renders them)
  const Image backend = renderGl(drawn);
  gl::EglContext context(apiFor(c.version));
  const Image exported = renderExported(dir, scene, apiFor(c.version), /*checkOffsets=*/true);
  const std::string label = caseName({c, 0});
  expectAgree(exported, backend, label, "exported", "gl");
  if (c.version == GlslVersion::Glsl330) {
    // The same program text, uniform values and draws on the same driver: the same bytes.
    const mesa::test::DiffStats d = mesa::test::compareImages(exported, backend, 0);
    EXPECT_EQ(d.maxAbs, 0) << label << ": " << d.over << " pixels differ";
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, ShaderExport, ::testing::ValuesIn(cases()), caseName);

// Exported programs are forward programs, straight-line code per light: 64 lights export, 65 are
// refused by glint shaders and export-web, naming the limit.
TEST(ShaderExportLimits, MoreThan64LightsAreRefused) {
  Scene s = meshMaterialScene();
  s.lights.assign(64, Light{});
  EXPECT_NO_THROW(exportShaders(s, GlslVersion::Glsl330));
  s.lights.push_back(Light{});
  for (auto f : {+[](const Scene& x) { exportShaders(x, GlslVersion::Essl300); }, +[](const Scene& x) { exportWebPage(x); }}) {
    try {
      f(s);
      ADD_FAILURE() << "65 lights exported";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("at most 64 enabled lights; this scene has 65"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace glint::gltest

namespace glint::gltest {
namespace {

// Per-vertex mesh materials (the materialIndex attribute), two-sided, in every dialect; GLSL ES
// 1.00 selects the material by constant indices in its fragment shader.
TEST(ShaderExportMeshMaterials, RoundTripInEveryDialect) {
  Scene s = meshMaterialScene();
  s.lightModel.twoSide = true;
  s.lightModel.colorControl = ColorControl::SeparateSpecular;
  for (GlslVersion v : {GlslVersion::Glsl330, GlslVersion::Essl300, GlslVersion::Essl100})
    for (Shading sh : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
      if (v == GlslVersion::Essl100 && sh == Shading::Flat) continue;
      const Scene scene = withShading(s, sh);
      const fs::path dir = glint::testing::freshDir() / (std::string(versionName(v)) + shadingName(sh));
      writeShaderFiles(exportShaders(scene, v), dir);
      const Image backend = renderGl(scene);
      gl::EglContext context(apiFor(v));
      expectAgree(renderExported(dir, scene, apiFor(v), true), backend,
                  std::string("mesh_materials_") + versionName(v) + "_" + shadingName(sh), "exported", "gl");
    }
}

}  // namespace
}  // namespace glint::gltest

namespace glint::gltest {
namespace {

// Hardening class 12: a symbolic link planted where the old writer put its temporary file (a name
// predictable from the PID) is never followed: the temporary files are made by mkstemp.
TEST(ShaderExportFiles, PlantedLinksAtPredictableNamesAreNotFollowed) {
  const fs::path dir = ::glint::testing::freshDir();
  const fs::path victim = dir / "victim.txt";
  ::glint::testing::writeFile(victim, "precious");
  fs::create_directories(dir / "out");
  for (const char* name : {"uniforms.json", "gouraud.vert", "gouraud.frag"})
    fs::create_symlink(victim, dir / "out" / ("." + std::string(name) + ".tmp" + std::to_string(::getpid())));
  const auto written = writeShaderFiles(exportShaders(defaultScene(), GlslVersion::Glsl330), dir / "out");
  EXPECT_FALSE(written.empty());
  EXPECT_EQ(::glint::testing::readFile(victim), "precious");
  EXPECT_NE(::glint::testing::readFile(dir / "out" / "uniforms.json").find("\"generator\": \"glint shaders\""), std::string::npos);
}

}  // namespace
}  // namespace glint::gltest
