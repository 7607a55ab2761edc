// The generated programs as text: per-light specialisation (the common cases carry no code for
// features they do not use), the dialects, std140 offsets, the uniform values against the
// rasterizer's set-up, and uniforms.json.
#include "gl/glsl_program.h"

#include <glint/error.h>
#include <glint/gl.h>
#include <glint/io.h>
#include <glint/lighting.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace glint::gltest {
namespace {

namespace fs = std::filesystem;
using gl::Dialect;

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

Scene oneLight(const Light& l, Shading shading) {
  Scene s = loadScene(fs::path(GLINT_SOURCE_DIR) / "tests" / "mesa" / "scenes" / "01_point_gouraud.json");
  s.lights = {l};
  s.render.shading = shading;
  for (Object& o : s.objects) o.shading.reset();
  return s;
}

const gl::ProgramText& only(const gl::SceneShaders& s) {
  EXPECT_EQ(s.programs.size(), 1u);
  return s.programs.at(0);
}

TEST(GlslProgram, ADirectionalLightCostsNoPositionalSpotOrAttenuationCode) {
  Light l;  // directional, no spot, infinite viewer: Mesa's cheapest case
  const gl::SceneShaders s = gl::generateSceneShaders(oneLight(l, Shading::Gouraud), Dialect::Glsl330);
  const std::string& vs = only(s).vertex;
  EXPECT_EQ(count(vs, "length(d)"), 0u) << vs;
  EXPECT_EQ(count(vs, "attenuation.x"), 0u) << vs;
  EXPECT_EQ(count(vs, "spotDirection.xyz"), 0u) << vs;
  EXPECT_EQ(count(vs, "attSpot"), 0u) << vs;
  EXPECT_EQ(count(vs, "normalize(dirToLight + v)"), 0u) << vs;  // the cached half vector instead
  EXPECT_EQ(count(vs, "halfInfinite.xyz"), 1u) << vs;
  EXPECT_EQ(count(vs, "normalize(-pEye)"), 0u) << vs;
  EXPECT_EQ(count(vs, "secondary +="), 0u) << vs;
}

TEST(GlslProgram, EachFeatureAddsItsOwnCode) {
  Light l;
  l.position = {1.0f, 2.0f, 3.0f, 1.0f};
  std::string vs = only(gl::generateSceneShaders(oneLight(l, Shading::Gouraud), Dialect::Glsl330)).vertex;
  EXPECT_EQ(count(vs, "length(d)"), 1u);
  EXPECT_EQ(count(vs, "attenuation.x"), 0u);  // (1, 0, 0): no attenuation code
  EXPECT_EQ(count(vs, "normalize(dirToLight + v)"), 1u);
  l.attenuation = {1.0f, 0.5f, 0.0f};
  vs = only(gl::generateSceneShaders(oneLight(l, Shading::Gouraud), Dialect::Glsl330)).vertex;
  EXPECT_EQ(count(vs, "attenuation.x"), 1u);
  EXPECT_EQ(count(vs, "spotDirection.xyz"), 0u);
  l.spotCutoff = 30.0f;
  vs = only(gl::generateSceneShaders(oneLight(l, Shading::Gouraud), Dialect::Glsl330)).vertex;
  EXPECT_EQ(count(vs, "spotDirection.xyz"), 1u);
  EXPECT_EQ(count(vs, "powUnit(t,"), 1u);
  Scene s = oneLight(l, Shading::Gouraud);
  s.lightModel.localViewer = true;
  s.lightModel.colorControl = ColorControl::SeparateSpecular;
  s.render.reflection = Reflection::Phong;
  const gl::ProgramText p = only(gl::generateSceneShaders(s, Dialect::Glsl330));
  EXPECT_EQ(count(p.vertex, "normalize(-pEye)"), 1u);
  EXPECT_EQ(count(p.vertex, "secondary += attSpot * spec"), 1u);
  EXPECT_EQ(count(p.vertex, "2.0 * nDotL * nEye - dirToLight"), 1u);
  EXPECT_EQ(count(p.fragment, "vFrontSecondary"), 2u);  // declared and summed per fragment
}

TEST(GlslProgram, OneUnrolledBlockPerLight) {
  Scene s = loadScene(fs::path(GLINT_SOURCE_DIR) / "tests" / "mesa" / "scenes" / "09_eight_lights.json");
  std::size_t enabled = std::count_if(s.lights.begin(), s.lights.end(), [](const Light& l) { return l.enabled; });
  for (int copies = 0; copies < 3; ++copies) s.lights.insert(s.lights.end(), s.lights.begin(), s.lights.begin() + 8);
  enabled = std::size_t(std::count_if(s.lights.begin(), s.lights.end(), [](const Light& l) { return l.enabled; }));
  const gl::SceneShaders shaders = gl::generateSceneShaders(s, Dialect::Glsl330);
  for (const gl::ProgramText& p : shaders.programs) {
    const std::string& lit = p.shading == Shading::Phong ? p.fragment : p.vertex;
    EXPECT_EQ(count(lit, "{  // light "), enabled);
    EXPECT_EQ(count(lit, "Light lights[" + std::to_string(enabled) + "];"), 1u);
    EXPECT_EQ(p.lightsBlockSize, enabled * 64);
  }
  EXPECT_EQ(shaders.lights.size(), enabled * 4);
}

TEST(GlslProgram, DialectsDifferOnlyWhereTheyMust) {
  Scene s = loadScene(fs::path(GLINT_SOURCE_DIR) / "tests" / "mesa" / "scenes" / "07_separate_specular.json");
  s.render.shading = Shading::Phong;
  for (Object& o : s.objects) o.shading.reset();
  const gl::ProgramText g330 = only(gl::generateSceneShaders(s, Dialect::Glsl330));
  const gl::ProgramText e300 = only(gl::generateSceneShaders(s, Dialect::Essl300));
  const gl::ProgramText e100 = only(gl::generateSceneShaders(s, Dialect::Essl100));
  EXPECT_EQ(g330.vertex.rfind("#version 330 core\n", 0), 0u);
  EXPECT_EQ(e300.vertex.rfind("#version 300 es\nprecision highp float;\n", 0), 0u);
  EXPECT_EQ(e300.fragment.rfind("#version 300 es\nprecision highp float;\n", 0), 0u);
  EXPECT_EQ(e100.fragment.rfind("#version 100\n#ifdef GL_FRAGMENT_PRECISION_HIGH\nprecision highp float;", 0), 0u);
  EXPECT_NE(g330.fragment.find("layout(std140) uniform Lights"), std::string::npos);
  EXPECT_NE(e300.fragment.find("layout(std140) uniform Materials"), std::string::npos);
  EXPECT_EQ(e100.fragment.find("uniform Lights"), std::string::npos);
  EXPECT_NE(e100.fragment.find("uniform Light lights["), std::string::npos);
  EXPECT_NE(e100.fragment.find("gl_FragColor"), std::string::npos);
  EXPECT_NE(e100.vertex.find("attribute vec3 position;"), std::string::npos);
  EXPECT_EQ(g330.lightsBlockSize, e300.lightsBlockSize);
  EXPECT_EQ(e100.lightsBlockSize, 0u);
  // No float suffixes or implicit int-to-float conversions that GLSL ES rejects: every literal has a point.
  for (const std::string* text : {&e100.vertex, &e100.fragment})
    EXPECT_EQ(text->find("0f"), std::string::npos);
}

TEST(GlslProgram, FlatShadingInGlslEs100IsASceneError) {
  Scene s = defaultScene();  // has a flat object
  try {
    gl::generateSceneShaders(s, Dialect::Essl100);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Scene);
    EXPECT_NE(std::string(e.what()).find("flat"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(gl::generateSceneShaders(s, Dialect::Essl300));
}

// The uniform values are the rasterizer's: resolveLight and prepareMaterial of the scene, the
// camera's matrices, at std140 offsets (every member a vec4).
TEST(GlslProgram, UniformValuesAreTheShadingModulesInEyeSpace) {
  const Scene s = loadScene(fs::path(GLINT_SOURCE_DIR) / "tests" / "mesa" / "scenes" / "05_two_side_inside.json");
  const gl::SceneShaders shaders = gl::generateSceneShaders(s, Dialect::Glsl330);
  const glm::mat4 eyeFromWorld = s.camera.eyeFromWorld();
  const LightingState state = makeLightingState(s, eyeFromWorld);
  ASSERT_EQ(shaders.lights.size(), state.lights.size() * 4);
  for (std::size_t i = 0; i < state.lights.size(); ++i) {
    const glsl::UniformValue& pos = shaders.lights[4 * i];
    EXPECT_EQ(pos.name, "lights[" + std::to_string(i) + "].position");
    EXPECT_EQ(pos.block, "Lights");
    EXPECT_EQ(pos.offset, 64 * i);
    EXPECT_EQ(pos.value[0], state.lights[i].position.x);
    EXPECT_EQ(pos.value[3], state.lights[i].directional ? 0.0f : 1.0f);
    EXPECT_EQ(shaders.lights[4 * i + 3].value[3], state.lights[i].cosCutoff);
    EXPECT_EQ(shaders.lights[4 * i + 3].offset, 64 * i + 48);
  }
  ASSERT_EQ(shaders.objects.size(), s.objects.size());
  const Object& o = s.objects[0];
  const auto& u = shaders.objects[0].uniforms;
  const glm::mat4 eyeFromObject = eyeFromWorld * o.worldFromObject;
  const glm::mat4 clip = s.camera.clipFromEye(s.image.width, s.image.height) * eyeFromObject;
  ASSERT_EQ(u[0].name, "clipFromObject");
  for (int k = 0; k < 16; ++k) EXPECT_EQ(u[0].value[std::size_t(k)], clip[k / 4][k % 4]);
  ASSERT_EQ(u[2].name, "normalFromObject");
  const glm::mat3 nm = normalMatrix(eyeFromObject);
  for (int k = 0; k < 9; ++k) EXPECT_EQ(u[2].value[std::size_t(k)], nm[k / 3][k % 3]);
  const PreparedMaterial front = prepareMaterial(state, o.material), back = prepareMaterial(state, o.back());
  auto find = [&](const std::string& name) -> const glsl::UniformValue& {
    auto it = std::find_if(u.begin(), u.end(), [&](const glsl::UniformValue& v) { return v.name == name; });
    EXPECT_NE(it, u.end()) << name;
    return *it;
  };
  const std::size_t stride = 32 + 48 * state.lights.size();
  EXPECT_EQ(find("frontMaterial[0].sceneColor").value[1], front.sceneColor.g);
  EXPECT_EQ(find("frontMaterial[0].sceneColor").value[3], front.alpha);
  EXPECT_EQ(find("frontMaterial[0].shininess").value[0], front.shininess);
  EXPECT_EQ(find("frontMaterial[0].products[0].diffuse").value[2], front.products[0].diffuse.b);
  EXPECT_EQ(find("frontMaterial[0].products[0].diffuse").offset, 32u + 16u);
  EXPECT_EQ(find("backMaterial[0].sceneColor").offset, stride);  // after frontMaterial[1]
  EXPECT_EQ(find("backMaterial[0].products[0].specular").value[0], back.products[0].specular.r);
  EXPECT_EQ(shaders.programs[shaders.objects[0].program].materialsBlockSize, 2 * stride);
}

// render.normalize: GL_NORMALIZE's division appears in "always" only (vertex stage, and the
// fragment stage for Phong); "rescale" folds GL_RESCALE_NORMAL's factor into normalFromObject.
TEST(GlslProgram, NormalizeModeDecidesWhereTheNormalIsRenormalized) {
  Scene s = loadScene(fs::path(GLINT_SOURCE_DIR) / "tests" / "mesa" / "scenes" / "19_normalize_rescale.json");
  for (Object& o : s.objects) o.shading.reset();
  for (NormalizeMode mode : {NormalizeMode::Always, NormalizeMode::Rescale, NormalizeMode::Off})
    for (Shading sh : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
      s.render.normalize = mode;
      s.render.shading = sh;
      const gl::SceneShaders shaders = gl::generateSceneShaders(s, Dialect::Glsl330);
      const gl::ProgramText& p = only(shaders);
      const bool always = mode == NormalizeMode::Always;
      EXPECT_EQ(count(p.vertex, "n = len > 0.0 ? n / len"), always ? 1u : 0u) << nameOf(mode) << " " << nameOf(sh);
      EXPECT_EQ(count(p.fragment, "n = len > 0.0 ? n / len"), always && sh == Shading::Phong ? 1u : 0u)
          << nameOf(mode) << " " << nameOf(sh);
      EXPECT_EQ(count(p.vertex, "GL_RESCALE_NORMAL's factor folded in"), mode == NormalizeMode::Rescale ? 1u : 0u) << p.vertex;
      EXPECT_EQ(count(p.vertex, "(render.normalize \"off\")"), mode == NormalizeMode::Off ? 2u : 0u) << p.vertex;
      // The uniform: the normal matrix, times f = 1 / |row 3 of M^-1| = 1 / |its column 3| for "rescale".
      for (std::size_t i = 0; i < s.objects.size(); ++i) {
        const glm::mat4 eyeFromObject = s.camera.eyeFromWorld() * s.objects[i].worldFromObject;
        glm::mat3 nm = normalMatrix(eyeFromObject);
        const glm::mat3 inv = glm::inverse(glm::mat3(eyeFromObject));
        const float f = 1.0f / std::sqrt(inv[0][2] * inv[0][2] + inv[1][2] * inv[1][2] + inv[2][2] * inv[2][2]);
        if (mode == NormalizeMode::Rescale) nm *= f;
        const auto& u = shaders.objects[i].uniforms;
        ASSERT_EQ(u[2].name, "normalFromObject");
        for (int k = 0; k < 9; ++k) EXPECT_NEAR(u[2].value[std::size_t(k)], nm[k / 3][k % 3], 1e-6f) << nameOf(mode);
      }
    }
}

TEST(GlslProgram, UniformsJsonDescribesEverythingAProgramNeeds) {
  const Scene s = defaultScene();
  const std::vector<ShaderFile> files = exportShaders(s, GlslVersion::Glsl330);
  std::vector<std::string> names;
  for (const ShaderFile& f : files) names.push_back(f.name);
  EXPECT_EQ(names, (std::vector<std::string>{"flat.vert", "flat.frag", "gouraud.vert", "gouraud.frag", "phong.vert",
                                             "phong.frag", "uniforms.json"}));
  const nlohmann::json j = nlohmann::json::parse(files.back().text);
  EXPECT_EQ(j["glsl"], "330");
  EXPECT_EQ(j["image"]["width"], s.image.width);
  EXPECT_EQ(j["state"]["depth_func"], "GL_LESS");
  EXPECT_EQ(j["attributes"]["position"]["location"], 0);
  EXPECT_FALSE(j["attributes"].contains("materialIndex"));
  EXPECT_EQ(j["programs"].size(), 3u);
  EXPECT_EQ(j["objects"].size(), s.objects.size());
  for (const auto& o : j["objects"]) {
    EXPECT_TRUE(o["program"] == "flat" || o["program"] == "gouraud" || o["program"] == "phong");
    EXPECT_EQ(o["uniforms"][0]["name"], "clipFromObject");
    EXPECT_EQ(o["uniforms"][0]["value"].size(), 16u);
  }
  // Floats read back exactly, printed short.
  const gl::SceneShaders shaders = gl::generateSceneShaders(s, Dialect::Glsl330);
  for (std::size_t i = 0; i < shaders.lights.size(); ++i)
    for (std::size_t k = 0; k < 4; ++k)
      EXPECT_EQ(float(j["uniforms"][i]["value"][k].get<double>()), shaders.lights[i].value[k]);
  EXPECT_NE(files.back().text.find("\"clear_color\": [0.04, 0.05, 0.08, 1.0]"), std::string::npos) << files.back().text.substr(0, 600);
}

}  // namespace
}  // namespace glint::gltest
