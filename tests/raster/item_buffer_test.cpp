// The rasterizer's item buffer (RasterRenderer::renderItems) against its own image: every
// triangle carries a colour that encodes its global index, so the rendered bytes say which
// triangle won each pixel, and the item buffer must say the same.
#include <glint/raster.h>

#include <gtest/gtest.h>

#include "../test_util.h"

#include <cmath>
#include <cstdint>
#include <vector>

namespace glint {
namespace {

// A material whose 8-bit colour, unlit (no lights, no ambient), is the number k: red k & 255,
// green k >> 8 (triangle t gets t + 1, so that no triangle is as black as the background).
Material indexMaterial(std::uint32_t k) {
  Material m;
  m.ambient = glm::vec4(0, 0, 0, 1);
  m.diffuse = glm::vec4(0, 0, 0, 1);
  m.emission = glm::vec4(float(k & 255u) / 255.0f, float(k >> 8) / 255.0f, 0.0f, 1.0f);
  return m;
}

// Triangles with their own vertices, triangle t lit with material first + t (mesh materials).
Object indexedObject(const std::vector<glm::vec3>& corners, std::uint32_t first) {
  auto mesh = std::make_shared<Mesh>();
  for (std::size_t v = 0; v < corners.size(); ++v) {
    const std::uint32_t t = std::uint32_t(v / 3);
    if (v % 3 == 0) mesh->materials.push_back(indexMaterial(first + t + 1));
    mesh->positions.push_back(corners[v]);
    mesh->normals.push_back({0, 0, 1});
    mesh->indices.push_back(std::uint32_t(v));
    mesh->vertexMaterial.push_back(std::uint16_t(t));
  }
  Object o;
  o.mesh = mesh;
  o.useMeshMaterials = true;
  o.shading = Shading::Flat;
  return o;
}

// A wavy grid of n x n quads seen obliquely (it hides parts of itself), a tilted sheet cutting
// through it, and a triangle crossing the near plane: more triangles than one primitive chunk
// holds, over several objects.
Scene overlappingScene(int width, int height) {
  Scene s;
  s.image.width = width;
  s.image.height = height;
  s.lightModel.ambient = glm::vec4(0, 0, 0, 1);
  s.camera.eye = {0.0f, -3.0f, 1.2f};
  s.camera.center = {0.0f, 0.0f, 0.0f};
  s.camera.up = {0.0f, 0.0f, 1.0f};
  s.camera.near = 0.5f;
  s.camera.far = 20.0f;
  const int n = 40;
  auto height_ = [](float x, float y) { return 0.3f * std::sin(4.0f * x) * std::cos(3.0f * y); };
  std::vector<glm::vec3> grid;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const float x0 = -1.5f + 3.0f * float(i) / n, x1 = -1.5f + 3.0f * float(i + 1) / n;
      const float y0 = -1.5f + 3.0f * float(j) / n, y1 = -1.5f + 3.0f * float(j + 1) / n;
      const glm::vec3 a{x0, y0, height_(x0, y0)}, b{x1, y0, height_(x1, y0)}, c{x1, y1, height_(x1, y1)},
          d{x0, y1, height_(x0, y1)};
      grid.insert(grid.end(), {a, b, c, a, c, d});
    }
  s.objects.push_back(indexedObject({{-2, -2, -1}, {2, -2, -1}, {0, 2, -1}}, 0));  // below everything
  s.objects.push_back(indexedObject(grid, 1));
  const std::uint32_t next = 1 + std::uint32_t(grid.size() / 3);
  s.objects.push_back(indexedObject({{-1, -1, -0.4f}, {1, 1, 0.4f}, {-1, 1, 0.4f}, {-1, -1, -0.4f}, {1, -1, -0.4f}, {1, 1, 0.4f}}, next));
  s.objects.push_back(indexedObject({{-0.3f, -3.4f, 1.0f}, {0.3f, -3.4f, 1.0f}, {0.0f, -2.0f, 0.6f}}, next + 2));  // through the near plane
  return s;
}

std::uint32_t decoded(const Image& image, int x, int y) {
  const std::uint8_t* p = image.pixel(x, y);
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8;
}

TEST(RasterItems, EachPixelNamesTheTriangleTheImageShows) {
  for (const auto& [w, h] : {std::pair{200, 150}, std::pair{67, 131}}) {
    const Scene scene = overlappingScene(w, h);
    RasterRenderer renderer(scene);
    Image image;
    renderer.render(image);
    std::vector<std::uint32_t> items;
    renderer.renderItems(items);
    ASSERT_EQ(items.size(), std::size_t(w) * std::size_t(h));
    int background = 0, clipped = 0;
    std::vector<bool> seen(scene.triangleCount(), false);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const std::uint32_t item = items[std::size_t(y) * std::size_t(w) + std::size_t(x)];
        const std::uint8_t* p = image.pixel(x, y);
        if (item == RasterRenderer::kNoItem) {
          ++background;
          EXPECT_EQ(p[0] | p[1] | p[2], 0) << x << "," << y;  // the background is black
          continue;
        }
        ASSERT_LT(item, scene.triangleCount());
        seen[item] = true;
        clipped += item == scene.triangleCount() - 1;
        EXPECT_EQ(decoded(image, x, y), item + 1) << x << "," << y;
      }
    int distinct = 0;
    for (bool b : seen) distinct += b;
    std::printf("%dx%d: %d background pixels, %d triangles visible, %d pixels of the clipped one\n", w, h, background,
                distinct, clipped);
    EXPECT_GT(background, 0);
    EXPECT_GT(distinct, 300);  // many, from several primitive chunks
    EXPECT_GT(clipped, 0);
    // Rendering the items did not disturb the next frame.
    Image again;
    renderer.render(again);
    EXPECT_EQ(again.rgba, image.rgba);
  }
}

TEST(RasterItems, SameForAnyThreadCountAndRenderer) {
  const Scene scene = overlappingScene(173, 97);
  std::vector<std::uint32_t> reference;
  RasterRenderer(scene, testing::withThreads(1)).renderItems(reference);
  for (int threads : {2, 3, 8}) {
    std::vector<std::uint32_t> items;
    RasterRenderer renderer(scene, testing::withThreads(threads));
    renderer.renderItems(items);
    EXPECT_EQ(items, reference) << threads;
    renderer.renderItems(items);  // and again from the same renderer
    EXPECT_EQ(items, reference) << threads;
  }
}

TEST(RasterItems, CullingAndAViewOtherThanTheScenes) {
  // One triangle facing the camera (index 0) in front of one facing away (index 1), each covering
  // the middle pixel of a 9 x 9 view.
  Scene scene;
  auto mesh = std::make_shared<Mesh>();
  mesh->positions = {{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}, {-1, -1, -1}, {0, 1, -1}, {1, -1, -1}};
  mesh->normals.assign(6, {0, 0, 1});
  mesh->indices = {0, 1, 2, 3, 4, 5};
  Object o;
  o.mesh = mesh;
  scene.objects.push_back(o);
  View view;
  view.width = view.height = 9;
  view.camera.eye = {0, 0, 3};
  const std::size_t middle = 4 * 9 + 4;
  std::vector<std::uint32_t> items;
  RasterRenderer(scene, view).renderItems(items);
  EXPECT_EQ(items[middle], 0u);
  EXPECT_EQ(items[0], RasterRenderer::kNoItem);
  scene.render.cull = Cull::Front;  // the front face goes: the back one shows
  RasterRenderer(scene, view).renderItems(items);
  EXPECT_EQ(items[middle], 1u);
  scene.render.cull = Cull::Back;
  view.camera.eye = {0, 0, -3};  // from behind, the second triangle faces the camera and is nearer
  RasterRenderer(scene, view).renderItems(items);
  EXPECT_EQ(items[middle], 1u);
}

}  // namespace
}  // namespace glint
