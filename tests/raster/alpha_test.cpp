// Alpha (docs/scene-format.md#alpha) in the rasterizer, against values worked out by hand: blending
// over an opaque quad, the alpha test's discards (no colour, no depth), the draw order of blend
// objects and of their triangles (render.sort_transparent), and thread-count independence.
#include <glint/raster.h>
#include <glint/scene.h>
#include <glint/texture.h>

#include <gtest/gtest.h>

#include "alpha_scenes.h"

#include <cmath>
#include <memory>

namespace glint {
namespace {

using testing::alphaBaseScene;
using testing::alphaQuad;
using testing::expectPixel;

bool sameBytes(const Image& a, const Image& b) { return a.width == b.width && a.height == b.height && a.rgba == b.rgba; }

RasterOptions threads(int n) {
  RasterOptions o;
  o.threads = n;
  return o;
}

TEST(RasterAlpha, BlendOverOpaqueIsExact) {
  // Listed first, drawn after the opaque quad: 0.25 red over blue.
  Scene s = alphaBaseScene(8);
  s.objects.push_back(alphaQuad(0.5f, {1, 0, 0, 0.25f}, AlphaMode::Blend));
  s.objects.push_back(alphaQuad(0.0f, {0, 0, 1, 1}, AlphaMode::Opaque));
  const Image out = rasterize(s);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) expectPixel(out, x, y, {0.25f, 0.0f, 0.75f, 0.25f * 0.25f + 0.75f * 1.0f}, "blend");
  // And the film: in float, exactly.
  RasterRenderer r(s, RasterOptions{});
  Film film;
  r.render(film);
  const float* f = film.pixel(3, 3);
  EXPECT_FLOAT_EQ(f[0], 0.25f);
  EXPECT_FLOAT_EQ(f[2], 0.75f);
  EXPECT_FLOAT_EQ(f[3], 0.8125f);
}

TEST(RasterAlpha, BlendIsDepthTestedAgainstOpaque) {
  // A blend quad behind an opaque one shows nowhere.
  Scene s = alphaBaseScene(8);
  s.objects.push_back(alphaQuad(0.0f, {1, 0, 0, 0.5f}, AlphaMode::Blend));
  s.objects.push_back(alphaQuad(0.5f, {0, 0, 1, 1}, AlphaMode::Opaque));
  const Image out = rasterize(s);
  expectPixel(out, 4, 4, {0, 0, 1, 1}, "hidden blend");
}

TEST(RasterAlpha, MaskDiscardsBelowTheCutoffAndWritesNoDepth) {
  // A 2x2 texture (replace, nearest) over 8x8 pixels: texels with alpha 153/255 = 0.6 pass the
  // cutoff 0.5, those with 102/255 = 0.4 are discarded. The mask quad is drawn first and nearer;
  // where it is discarded it writes no depth, so the blue quad drawn after it behind shows.
  auto image = std::make_shared<TextureImage>();
  TextureLevel l;
  l.width = l.height = 2;
  l.rgba = {0, 255, 0, 153, 255, 255, 0, 102, 255, 0, 255, 102, 0, 255, 255, 153};  // (0,0) (1,0) (0,1) (1,1)
  image->levels.push_back(l);
  buildMipmaps(*image);
  Scene s = alphaBaseScene(8);
  Object card = alphaQuad(0.5f, {1, 1, 1, 1}, AlphaMode::Mask);
  Texture t;
  t.image = image;
  t.env = TextureEnv::Replace;
  t.minFilter = t.magFilter = TextureFilter::Nearest;
  card.material.texture = t;
  card.material.alphaCutoff = 0.5f;
  s.objects.push_back(card);
  s.objects.push_back(alphaQuad(0.0f, {0, 0, 1, 1}, AlphaMode::Opaque));
  const Image out = rasterize(s);
  const glm::vec4 blue{0, 0, 1, 1};
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      const int i = x / 4, j = (7 - y) / 4;  // texel column, row from the bottom
      const std::uint8_t* tx = &l.rgba[std::size_t(4 * (j * 2 + i))];
      const glm::vec4 texel{tx[0] / 255.0f, tx[1] / 255.0f, tx[2] / 255.0f, tx[3] / 255.0f};
      expectPixel(out, x, y, tx[3] == 153 ? texel : blue, "mask");
    }
  // The same with the alpha from the diffuse colour (no texture): 0.4 < 0.5 discards everything.
  Scene plain = alphaBaseScene(8);
  plain.objects.push_back(alphaQuad(0.5f, {1, 0, 0, 0.4f}, AlphaMode::Mask));
  plain.objects.push_back(alphaQuad(0.0f, {0, 0, 1, 1}, AlphaMode::Opaque));
  expectPixel(rasterize(plain), 2, 5, blue, "untextured mask below the cutoff");
  plain.objects[0].material.alphaCutoff = 0.4f;  // GL_GEQUAL: equal passes
  expectPixel(rasterize(plain), 2, 5, {1, 0, 0, 0.4f}, "untextured mask at the cutoff");
}

TEST(RasterAlpha, BlendObjectsAreSortedBackToFront) {
  // Red 0.5 in front, green 0.5 behind, over black: green first, then red, in either scene order.
  // green: (0, 0.5, 0, 0.5 * 0.5 + 0.5 * 1 = 0.75); red over it: (0.5, 0.25, 0, 0.5 * 0.5 + 0.5 * 0.75).
  Scene a = alphaBaseScene(8);
  a.objects.push_back(alphaQuad(0.5f, {1, 0, 0, 0.5f}, AlphaMode::Blend));
  a.objects.push_back(alphaQuad(0.0f, {0, 1, 0, 0.5f}, AlphaMode::Blend));
  Scene b = a;
  std::swap(b.objects[0], b.objects[1]);
  const Image ia = rasterize(a), ib = rasterize(b);
  EXPECT_TRUE(sameBytes(ia, ib));
  expectPixel(ia, 4, 4, {0.5f, 0.25f, 0.0f, 0.625f}, "sorted");
}

// One blend object of two triangles, each covering the whole image, the near one (red) first in
// the file, the far one (green) second; vertex colours carry their alpha.
Scene twoTriangleScene(bool sortTransparent) {
  Scene s = alphaBaseScene(8);
  s.render.sortTransparent = sortTransparent;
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
  return s;
}

TEST(RasterAlpha, SortTransparentDrawsTrianglesBackToFront) {
  // File order: red first (0.5, 0, 0, 0.75), then green over it (no depth was written):
  // (0.25, 0.5, 0, 0.5 * 0.5 + 0.5 * 0.75 = 0.625). Sorted: green first, then red: (0.5, 0.25, 0, 0.625).
  expectPixel(rasterize(twoTriangleScene(false)), 3, 3, {0.25f, 0.5f, 0.0f, 0.625f}, "file order");
  expectPixel(rasterize(twoTriangleScene(true)), 3, 3, {0.5f, 0.25f, 0.0f, 0.625f}, "sorted");
}

TEST(RasterAlpha, MixedMeshMaterialsSplitIntoPasses) {
  // A mesh with a blend material (near, listed first) and an opaque one (far): the opaque triangle
  // is drawn in the first pass, the blend one over it.
  Scene s = alphaBaseScene(8);
  s.lightModel.ambient = {0, 0, 0, 1};
  auto mesh = std::make_shared<Mesh>();
  mesh->positions = {{-3, -3, 0.5f}, {5, -3, 0.5f}, {-3, 5, 0.5f}, {-3, -3, 0}, {5, -3, 0}, {-3, 5, 0}};
  mesh->normals.assign(6, glm::vec3(0, 0, 1));
  mesh->indices = {0, 1, 2, 3, 4, 5};
  Material glass, wall;  // emission only (no lights, no ambient): the colour is the emission
  glass.ambient = wall.ambient = {0, 0, 0, 1};
  glass.diffuse = {0, 0, 0, 0.25f};
  glass.emission = {1, 0, 0, 1};
  glass.alphaMode = AlphaMode::Blend;
  wall.diffuse = {0, 0, 0, 1};
  wall.emission = {0, 0, 1, 1};
  mesh->materials = {glass, wall};
  mesh->vertexMaterial = {0, 0, 0, 1, 1, 1};
  Object o;
  o.mesh = mesh;
  o.useMeshMaterials = true;
  s.objects.push_back(o);
  expectPixel(rasterize(s), 3, 3, {0.25f, 0.0f, 0.75f, 0.8125f}, "mixed");
}

TEST(RasterAlpha, SameBytesForAnyThreadCount) {
  Scene s = alphaBaseScene(200);
  s.render.sortTransparent = true;
  for (int k = 0; k < 6; ++k) {
    s.objects.push_back(alphaQuad(0.1f * float(k), {0.2f * float(k), 0.5f, 1.0f - 0.15f * float(k), 0.3f + 0.1f * float(k)},
                             k % 3 == 0 ? AlphaMode::Opaque : k % 3 == 1 ? AlphaMode::Blend : AlphaMode::Mask, 0.3f + 0.1f * float(k)));
    s.objects.back().worldFromObject[3] = glm::vec4(0.1f * float(k) - 0.3f, 0.05f * float(k), 0, 1);
  }
  s.objects.push_back(twoTriangleScene(true).objects[0]);
  const Image one = rasterize(s, threads(1));
  for (int n : {2, 3, 8}) EXPECT_TRUE(sameBytes(one, rasterize(s, threads(n)))) << n << " threads";
}

}  // namespace
}  // namespace glint
