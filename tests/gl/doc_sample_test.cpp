// docs/glsl.md's "A minimal program", compiled as the document shows it (extracted at build
// time), drawing every object of exported scenes: its image must be the gl backend's.
#define GL_GLEXT_PROTOTYPES 1
#include "glsl_doc_sample.inc"

#include "gl/egl_context.h"

#include "../test_util.h"

#include <glint/compare.h>
#include <glint/gl.h>
#include <glint/io.h>

#include <gtest/gtest.h>

namespace glint {
namespace {

Image drawWithDocSample(const Scene& scene, const std::filesystem::path& dir) {
  writeShaderFiles(exportShaders(scene, GlslVersion::Glsl330), dir);
  const nlohmann::json j = nlohmann::json::parse(readText((dir / "uniforms.json").string()));
  gl::EglContext context(gl::Api::GlCore33);
  gl::Framebuffer framebuffer(scene.image.width, scene.image.height);
  framebuffer.bind();
  // "Clear with state.clear_color and depth 1.0 before the first object."
  const std::vector<float> clear = j["state"]["clear_color"].get<std::vector<float>>();
  glClearColor(clear[0], clear[1], clear[2], clear[3]);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    const Mesh& m = *scene.objects[k].mesh;
    std::vector<float> positions, normals;
    for (const glm::vec3& p : m.positions) positions.insert(positions.end(), {p.x, p.y, p.z});
    for (const glm::vec3& n : m.normals) normals.insert(normals.end(), {n.x, n.y, n.z});
    const std::vector<unsigned> indices(m.indices.begin(), m.indices.end());
    drawExported(dir.string(), int(k), positions, normals, indices);
  }
  glFinish();
  Image out;
  framebuffer.read(out);
  gl::checkGlError("doc sample");
  return out;
}

class GlslDocSample : public ::testing::TestWithParam<const char*> {};

TEST_P(GlslDocSample, DrawsTheGlBackendsImage) {
  const Scene scene = loadScene(std::string(GLINT_SOURCE_DIR) + "/" + GetParam());
  const Image expected = renderGl(scene);
  const Image got = drawWithDocSample(scene, testing::freshDir());
  const ImageDiff d = compareImages(got, expected, 0);
  EXPECT_EQ(d.pixelsOver, 0) << "max difference " << d.maxAbs << "/255";
}

// Gouraud with a positional light; spot lights with attenuation; several objects, culling and a
// perspective camera; eight lights; two-sided lighting (the sample's one-material programs).
INSTANTIATE_TEST_SUITE_P(Scenes, GlslDocSample,
                         ::testing::Values("tests/mesa/scenes/01_point_gouraud.json", "tests/mesa/scenes/03_spot_attenuation.json",
                                           "tests/mesa/scenes/08_ortho_transforms.json", "tests/mesa/scenes/09_eight_lights.json",
                                           "tests/mesa/scenes/05_two_side_inside.json", "scenes/default.json"));

}  // namespace
}  // namespace glint
