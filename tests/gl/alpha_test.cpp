// Alpha in the gl backend (docs/scene-format.md#alpha): the rasterizer's hand-computed cases
// (tests/raster/alpha_test.cpp) drawn through OpenGL, and the Mesa alpha scenes with
// render.sort_transparent switched, against Mesa's fixed function and the rasterizer.
#include "gl_test_util.h"

#include "../mesa/mesa_gl.h"

#include <glint/gl.h>
#include <glint/io.h>
#include <glint/raster.h>
#include <glint/texture.h>

#include <gtest/gtest.h>

#include "../alpha_scenes.h"

#include <memory>

namespace glint::gltest {
namespace {

using testing::alphaBaseScene;
using testing::alphaQuad;
using testing::expectPixel;

TEST(GlAlpha, BlendOverOpaqueIsExact) {
  Scene s = alphaBaseScene(8);
  s.objects.push_back(alphaQuad(0.5f, {1, 0, 0, 0.25f}, AlphaMode::Blend));
  s.objects.push_back(alphaQuad(0.0f, {0, 0, 1, 1}, AlphaMode::Opaque));
  const Image gl = renderGl(s);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) expectPixel(gl, x, y, {0.25f, 0.0f, 0.75f, 0.8125f}, "blend");
  EXPECT_EQ(gl.rgba, rasterize(s).rgba);
}

TEST(GlAlpha, MaskDiscardsBelowTheCutoffAndWritesNoDepth) {
  auto image = std::make_shared<TextureImage>();
  TextureLevel l;
  l.width = l.height = 2;
  l.rgba = {0, 255, 0, 153, 255, 255, 0, 102, 255, 0, 255, 102, 0, 255, 255, 153};
  image->levels.push_back(l);
  buildMipmaps(*image);
  Scene s = alphaBaseScene(8);
  Object card = alphaQuad(0.5f, {1, 1, 1, 1}, AlphaMode::Mask);
  Texture t;
  t.image = image;
  t.env = TextureEnv::Replace;
  t.minFilter = t.magFilter = TextureFilter::Nearest;
  card.material.texture = t;
  s.objects.push_back(card);
  s.objects.push_back(alphaQuad(0.0f, {0, 0, 1, 1}, AlphaMode::Opaque));
  const Image gl = renderGl(s);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      const std::uint8_t* tx = &l.rgba[std::size_t(4 * (((7 - y) / 4) * 2 + x / 4))];
      const glm::vec4 want = tx[3] == 153 ? glm::vec4(tx[0], tx[1], tx[2], tx[3]) / 255.0f : glm::vec4(0, 0, 1, 1);
      expectPixel(gl, x, y, want, "mask");
    }
  EXPECT_EQ(gl.rgba, rasterize(s).rgba);
}

TEST(GlAlpha, BlendObjectsAndTrianglesAreSorted) {
  Scene a = alphaBaseScene(8);
  a.objects.push_back(alphaQuad(0.5f, {1, 0, 0, 0.5f}, AlphaMode::Blend));
  a.objects.push_back(alphaQuad(0.0f, {0, 1, 0, 0.5f}, AlphaMode::Blend));
  Scene b = a;
  std::swap(b.objects[0], b.objects[1]);
  const Image ga = renderGl(a);
  EXPECT_EQ(ga.rgba, renderGl(b).rgba);
  expectPixel(ga, 4, 4, {0.5f, 0.25f, 0.0f, 0.625f}, "sorted objects");

  // One blend object of two whole-image triangles, the near (red) first in the file.
  Scene s = alphaBaseScene(8);
  auto mesh = std::make_shared<Mesh>();
  mesh->positions = {{-3, -3, 0.5f}, {5, -3, 0.5f}, {-3, 5, 0.5f}, {-3, -3, 0}, {5, -3, 0}, {-3, 5, 0}};
  mesh->normals.assign(6, glm::vec3(0, 0, 1));
  const glm::vec4 red{1, 0, 0, 0.5f}, green{0, 1, 0, 0.5f};
  mesh->colors = {red, red, red, green, green, green};
  mesh->indices = {0, 1, 2, 3, 4, 5};
  Object o;
  o.mesh = mesh;
  o.lighting = false;
  o.material.alphaMode = AlphaMode::Blend;
  s.objects.push_back(o);
  expectPixel(renderGl(s), 3, 3, {0.25f, 0.5f, 0.0f, 0.625f}, "file order");
  s.render.sortTransparent = true;
  expectPixel(renderGl(s), 3, 3, {0.5f, 0.25f, 0.0f, 0.625f}, "sort_transparent");
}

// The Mesa alpha scenes with render.sort_transparent the other way from their files.
TEST(GlAlpha, SortTransparentSwitchedAgreesWithMesaAndRaster) {
  for (const char* file : {"28_alpha_blend.json", "29_alpha_mask.json"}) {
    Scene scene = loadScene(std::filesystem::path(GLINT_SOURCE_DIR) / "tests/mesa/scenes" / file);
    scene.render.sortTransparent = !scene.render.sortTransparent;
    const std::string label = std::string(file) + (scene.render.sortTransparent ? " sorted" : " file order");
    const Image gl = renderGl(scene);
    expectAgree(gl, mesa::renderWithMesa(scene), label, "gl", "mesa_ff");
    expectAgree(gl, rasterize(scene), label, "gl", "raster");
    expectAgree(rasterize(scene), mesa::renderWithMesa(scene), label, "raster", "mesa_ff");
  }
}

}  // namespace
}  // namespace glint::gltest
