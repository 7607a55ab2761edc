// Colour material (glColorMaterial, OpenGL 2.1 §2.14.3) against Mesa on the differential scenes 23
// (OBJ vertex colours, glTF COLOR_0, scene-wide and per-object modes) and 24 (constant colours as
// specular, emission, one face's diffuse): glint with colour material matches Mesa with it (the
// differential suite's check), and glint with it turned off is far outside the tolerance against
// Mesa with it on, so the scenes can fail. Mesa's feedback colours are held to glint::shade with
// the colour applied, vertex by vertex.
#include "mesa_gl.h"
#include "mesa_test_util.h"

#include <glint/io.h>
#include <glint/lighting.h>
#include <glint/raster.h>

#include <GL/gl.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

namespace glint::mesa::test {
namespace {

constexpr int kTolerance = 3;  // as differential_test.cpp
constexpr double kMaxOverFraction = 0.01;
constexpr double kMaxMeanAbs = 0.5;

Scene withoutColorMaterial(Scene s) {
  s.lightModel.colorMaterial = {};
  for (Object& o : s.objects) {
    o.colorMaterial = ColorMaterial{};  // "none"
  }
  return s;
}

TEST(MesaColorMaterial, OffDiffersFromMesaOn) {
  for (const char* name : {"23_color_material_diffuse.json", "24_color_material_specular_emission.json"}) {
    const Scene scene = loadScene(sceneDir() / name);
    const Image mesa = renderWithMesa(scene);
    const DiffStats on = compareImages(rasterize(scene), mesa, kTolerance);
    const DiffStats off = compareImages(rasterize(withoutColorMaterial(scene)), mesa, kTolerance);
    std::printf("[ colormat ] %s: on %.3f%% over, mean %.4f/255; off %.3f%% over, mean %.4f/255\n", name,
                100.0 * on.overFraction, on.meanAbs, 100.0 * off.overFraction, off.meanAbs);
    EXPECT_TRUE(on.overFraction <= kMaxOverFraction && on.meanAbs <= kMaxMeanAbs) << name;
    EXPECT_GT(off.overFraction, 10 * kMaxOverFraction) << name;
    EXPECT_GT(off.meanAbs, 4 * kMaxMeanAbs) << name;
  }
}

// applyObjectState leaves GL_COLOR_MATERIAL as the object has it, with the face and mode.
TEST(MesaColorMaterial, ObjectStateSetsGlColorMaterial) {
  MesaContext& ctx = MesaContext::instance();
  ctx.bindFramebuffer(8, 8);
  Scene s;
  applySceneState(s, ctx.maxLights());
  Object o;
  applyObjectState(s, o);
  EXPECT_FALSE(glIsEnabled(GL_COLOR_MATERIAL));
  o.colorMaterial = ColorMaterial{ColorMaterialMode::Specular, Face::Back};
  applyObjectState(s, o);
  EXPECT_TRUE(glIsEnabled(GL_COLOR_MATERIAL));
  GLint face = 0, mode = 0;
  glGetIntegerv(GL_COLOR_MATERIAL_FACE, &face);
  glGetIntegerv(GL_COLOR_MATERIAL_PARAMETER, &mode);
  EXPECT_EQ(face, GL_BACK);
  EXPECT_EQ(mode, GL_SPECULAR);
  glDisable(GL_COLOR_MATERIAL);
}

// Mesa's lit vertex colours (GL_FEEDBACK) against glint::shade with each vertex's colour applied,
// within 1/255: a small triangle, every mode, vertex colours (glColorPointer). Not a constant
// glColor: Mesa 22's feedback path lights a disabled colour array's current value with the
// glMaterial value instead (measured; its rendered images do follow glColor, scene 24).
TEST(MesaColorMaterial, FeedbackColoursMatchShade) {
  for (const auto& n : kColorMaterialNames) {
    if (n.value == ColorMaterialMode::None) continue;
    for (bool vertexColors : {true}) {
      Scene s;
      s.image.width = s.image.height = 64;
      s.lightModel.ambient = {0.2f, 0.25f, 0.3f, 1};
      s.lightModel.colorMaterial.mode = n.value;
      Light l;
      l.position = {1, 2, 3, 0};
      l.ambient = {0.1f, 0.1f, 0.05f, 1};
      l.diffuse = {0.8f, 0.7f, 0.6f, 1};
      l.specular = {0.9f, 0.9f, 0.9f, 1};
      s.lights.push_back(l);
      Mesh m;
      m.positions = {{-0.5f, -0.5f, 0}, {0.5f, -0.4f, 0.1f}, {0, 0.5f, -0.1f}};
      m.normals = {glm::normalize(glm::vec3(0.1f, 0.2f, 1)), glm::normalize(glm::vec3(-0.2f, 0, 1)), glm::vec3(0, 0, 1)};
      m.indices = {0, 1, 2};
      if (vertexColors) m.colors = {{0.9f, 0.1f, 0.2f, 0.5f}, {0.2f, 0.8f, 0.3f, 1.0f}, {0.1f, 0.3f, 0.7f, 0.25f}};
      Object o;
      o.mesh = std::make_shared<const Mesh>(m);
      o.material.ambient = {0.3f, 0.2f, 0.1f, 1};
      o.material.diffuse = {0.4f, 0.5f, 0.6f, 0.75f};
      o.material.specular = {0.3f, 0.3f, 0.4f, 1};
      o.material.emission = {0.05f, 0.02f, 0.0f, 1};
      o.material.shininess = 16;
      o.color = {0.7f, 0.4f, 0.2f, 0.6f};
      s.objects.push_back(o);
      const std::vector<glm::vec4> mesa = feedbackColors(s);
      ASSERT_EQ(mesa.size(), 3u);
      const glm::mat4 eyeFromWorld = s.camera.eyeFromWorld();
      const LightingState state = makeLightingState(s, eyeFromWorld);
      const ColorMaterialTerms terms = prepareColorMaterial(state, o.material, n.value);
      PreparedMaterial pm;
      for (std::size_t v = 0; v < 3; ++v) {
        applyColor(terms, vertexColors ? m.colors[v] : o.color, pm);
        const glm::vec3 pEye(eyeFromWorld * glm::vec4(m.positions[v], 1));
        const glm::vec3 nEye = glm::normalize(normalMatrix(eyeFromWorld) * m.normals[v]);
        const glm::vec4 want = combine(shade(state, pm, pEye, nEye));
        for (int k = 0; k < 4; ++k)
          EXPECT_NEAR(mesa[v][k], want[k], 1.0f / 255.0f) << n.name << (vertexColors ? " vertex" : " constant") << " v" << v << " c" << k;
      }
    }
  }
}

}  // namespace
}  // namespace glint::mesa::test
